#include "aniclipart/svg/parse_color.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "svg/number_lexer.h"

namespace aniclipart::svg {

namespace {

int hex_value(char ch) {
  if (ch >= '0' && ch <= '9') return ch - '0';
  if (ch >= 'a' && ch <= 'f') return ch - 'a' + 10;
  if (ch >= 'A' && ch <= 'F') return ch - 'A' + 10;
  return -1;
}

float unit(double v) { return static_cast<float>(std::clamp(v, 0.0, 1.0)); }

std::optional<Rgba> parse_hex(std::string_view h) {
  if (h.size() != 3 && h.size() != 4 && h.size() != 6 && h.size() != 8) return std::nullopt;
  int d[8];
  for (size_t i = 0; i < h.size(); ++i)
    if ((d[i] = hex_value(h[i])) < 0) return std::nullopt;
  auto byte = [](int v) { return static_cast<float>(v / 255.0); };
  switch (h.size()) {
    case 3: return Rgba{byte(d[0] * 17), byte(d[1] * 17), byte(d[2] * 17), 1.0f};
    case 4: return Rgba{byte(d[0] * 17), byte(d[1] * 17), byte(d[2] * 17), byte(d[3] * 17)};
    case 6: return Rgba{byte(d[0] * 16 + d[1]), byte(d[2] * 16 + d[3]), byte(d[4] * 16 + d[5]), 1.0f};
    case 8:
      return Rgba{byte(d[0] * 16 + d[1]), byte(d[2] * 16 + d[3]), byte(d[4] * 16 + d[5]),
                  byte(d[6] * 16 + d[7])};
    default: return std::nullopt;
  }
}

// One argument of rgb()/hsl(): a number with an optional '%'.
struct Arg {
  double v = 0;
  bool percent = false;
};

// Parses "a, b, c[, d]" or "a b c[ / d]"; returns the number of arguments, or -1.
int parse_args(std::string_view body, Arg out[4]) {
  detail::Cursor c(body);
  int n = 0;
  bool commas = false, slash = false;
  detail::skip_ws(c);
  while (!c.at_end()) {
    if (n == 4) return -1;
    if (n > 0) {
      detail::skip_ws(c);
      if (c.peek() == ',') {
        if (n == 1) commas = true;
        else if (!commas) return -1;
        ++c.p;
      } else if (c.peek() == '/') {
        if (commas || n != 3) return -1;
        slash = true;
        ++c.p;
      } else if (commas) {
        return -1;
      }
      detail::skip_ws(c);
    }
    if (detail::read_number(c, out[n].v) != detail::NumberStatus::Ok) return -1;
    if (c.peek() == '%') {
      out[n].percent = true;
      ++c.p;
    }
    ++n;
    detail::skip_ws(c);
  }
  if (n == 4 && !commas && !slash) return -1;
  return n;
}

float alpha_of(const Arg& a) { return unit(a.percent ? a.v / 100.0 : a.v); }

double hue_to_rgb(double m1, double m2, double h) {
  if (h < 0) h += 1;
  if (h > 1) h -= 1;
  if (h * 6 < 1) return m1 + (m2 - m1) * h * 6;
  if (h * 2 < 1) return m2;
  if (h * 3 < 2) return m1 + (m2 - m1) * (2.0 / 3.0 - h) * 6;
  return m1;
}

}  // namespace

std::optional<Rgba> parse_color(std::string_view text) {
  const std::string_view t = detail::trim(text);
  if (t.empty()) return std::nullopt;
  if (t[0] == '#') return parse_hex(t.substr(1));
  const size_t open = t.find('(');
  if (open == std::string_view::npos) return named_color(detail::ascii_lower(t));
  if (t.back() != ')') return std::nullopt;
  const std::string fn = detail::ascii_lower(detail::trim(t.substr(0, open)));
  Arg a[4];
  const int n = parse_args(t.substr(open + 1, t.size() - open - 2), a);
  if (n != 3 && n != 4) return std::nullopt;
  Rgba out;
  if (fn == "rgb" || fn == "rgba") {
    // CSS forbids mixing numbers and percentages among r, g, b.
    if (a[0].percent != a[1].percent || a[1].percent != a[2].percent) return std::nullopt;
    for (int i = 0; i < 3; ++i) {
      const double v = a[i].percent ? a[i].v / 100.0 : a[i].v / 255.0;
      (i == 0 ? out.r : i == 1 ? out.g : out.b) = unit(v);
    }
  } else if (fn == "hsl" || fn == "hsla") {
    if (a[0].percent || !a[1].percent || !a[2].percent) return std::nullopt;
    double h = std::fmod(a[0].v, 360.0) / 360.0;
    if (h < 0) h += 1;
    const double s = std::clamp(a[1].v / 100.0, 0.0, 1.0), l = std::clamp(a[2].v / 100.0, 0.0, 1.0);
    const double m2 = l <= 0.5 ? l * (s + 1) : l + s - l * s;
    const double m1 = l * 2 - m2;
    out.r = unit(hue_to_rgb(m1, m2, h + 1.0 / 3.0));
    out.g = unit(hue_to_rgb(m1, m2, h));
    out.b = unit(hue_to_rgb(m1, m2, h - 1.0 / 3.0));
  } else {
    return std::nullopt;
  }
  out.a = n == 4 ? alpha_of(a[3]) : 1.0f;
  return out;
}

}  // namespace aniclipart::svg
