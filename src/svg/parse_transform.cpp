#include "aniclipart/svg/parse_transform.h"

#include <cmath>
#include <string>

#include "svg/number_lexer.h"

namespace aniclipart::svg {

namespace {
constexpr double kPi = 3.14159265358979323846;

bool is_alpha(char ch) { return (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z'); }

// Exact sine and cosine for multiples of 90 degrees, so rotate(90) maps integers to integers.
void sin_cos_deg(double deg, double& s, double& c) {
  const double r = std::fmod(deg, 360.0);
  if (r == 0) { s = 0; c = 1; return; }
  if (r == 90 || r == -270) { s = 1; c = 0; return; }
  if (r == 180 || r == -180) { s = 0; c = -1; return; }
  if (r == 270 || r == -90) { s = -1; c = 0; return; }
  s = std::sin(r * kPi / 180);
  c = std::cos(r * kPi / 180);
}
}  // namespace

bool parse_transform(std::string_view text, Affine& out) {
  detail::Cursor c(text);
  Affine total;
  detail::skip_ws(c);
  while (!c.at_end()) {
    const char* name_begin = c.p;
    while (!c.at_end() && is_alpha(c.peek())) ++c.p;
    const std::string name(name_begin, c.p);
    detail::skip_ws(c);
    if (name.empty() || c.peek() != '(') return false;
    ++c.p;
    double v[6];
    int n = 0;
    detail::skip_ws(c);
    while (!c.at_end() && c.peek() != ')') {
      if (n > 0) detail::skip_comma_ws(c);
      if (n == 6) return false;
      if (detail::read_number(c, v[n]) != detail::NumberStatus::Ok) return false;
      ++n;
      detail::skip_ws(c);
    }
    if (c.peek() != ')') return false;
    ++c.p;
    Affine t;
    if (name == "matrix") {
      if (n != 6) return false;
      t = Affine{v[0], v[1], v[2], v[3], v[4], v[5]};
    } else if (name == "translate") {
      if (n != 1 && n != 2) return false;
      t = Affine::translate(v[0], n == 2 ? v[1] : 0);
    } else if (name == "scale") {
      if (n != 1 && n != 2) return false;
      t = Affine::scale(v[0], n == 2 ? v[1] : v[0]);
    } else if (name == "rotate") {
      if (n != 1 && n != 3) return false;
      double s, co;
      sin_cos_deg(v[0], s, co);
      t = Affine{co, s, -s, co, 0, 0};
      if (n == 3) t = Affine::translate(v[1], v[2]) * t * Affine::translate(-v[1], -v[2]);
    } else if (name == "skewX") {
      if (n != 1) return false;
      t = Affine{1, 0, std::tan(v[0] * kPi / 180), 1, 0, 0};
    } else if (name == "skewY") {
      if (n != 1) return false;
      t = Affine{1, std::tan(v[0] * kPi / 180), 0, 1, 0, 0};
    } else {
      return false;
    }
    total = total * t;
    detail::skip_comma_ws(c);
  }
  for (double x : {total.a, total.b, total.c, total.d, total.e, total.f})
    if (!std::isfinite(x)) return false;
  out = total;
  return true;
}

}  // namespace aniclipart::svg
