#include "svg/number_lexer.h"

#include <charconv>
#include <cstring>
#include <cmath>
#include <system_error>

namespace aniclipart::svg::detail {

bool skip_ws(Cursor& c) {
  const char* start = c.p;
  while (c.p < c.end && is_ws(*c.p)) ++c.p;
  return c.p != start;
}

bool skip_comma_ws(Cursor& c) {
  skip_ws(c);
  bool comma = false;
  if (c.p < c.end && *c.p == ',') {
    ++c.p;
    comma = true;
    skip_ws(c);
  }
  return comma;
}

static bool is_digit(char ch) { return ch >= '0' && ch <= '9'; }

NumberStatus read_number(Cursor& c, double& out) {
  const char* s = c.p;
  const char* q = s;
  bool negative = false;
  if (q < c.end && (*q == '+' || *q == '-')) {
    negative = *q == '-';
    ++q;
  }
  const char* mantissa = q;
  size_t int_digits = 0, frac_digits = 0;
  while (q < c.end && is_digit(*q)) ++q, ++int_digits;
  if (q < c.end && *q == '.') {
    const char* dot = q;
    ++q;
    while (q < c.end && is_digit(*q)) ++q, ++frac_digits;
    if (frac_digits == 0) {
      // "1." is a number followed by '.'; a lone "." is not a number.
      q = dot;
      if (int_digits == 0) return NumberStatus::Invalid;
    }
  }
  if (int_digits == 0 && frac_digits == 0) {
    // "NaN", "Inf", "Infinity" are not SVG numbers; they are refused like overflow, as a document
    // that contains them is broken rather than merely unsupported.
    for (const char* word : {"infinity", "inf", "nan"}) {
      const size_t n = std::strlen(word);
      if (static_cast<size_t>(c.end - q) >= n && iequals(std::string_view(q, n), word)) {
        c.p = q + n;
        out = 0;
        return NumberStatus::OutOfRange;
      }
    }
    return NumberStatus::Invalid;
  }
  // An exponent only counts when digits follow ("1e" followed by "m" is the number 1 then "em").
  if (q < c.end && (*q == 'e' || *q == 'E')) {
    const char* e = q + 1;
    if (e < c.end && (*e == '+' || *e == '-')) ++e;
    if (e < c.end && is_digit(*e)) {
      while (e < c.end && is_digit(*e)) ++e;
      q = e;
    }
  }
  double v = 0;
  auto res = std::from_chars(mantissa, q, v, std::chars_format::general);
  c.p = q;
  if (res.ec == std::errc::result_out_of_range) {
    // Underflow (1e-400) is harmless: treat as zero. Overflow is out of range.
    bool exp_negative = false;
    for (const char* t = mantissa; t < q; ++t)
      if ((*t == 'e' || *t == 'E') && t + 1 < q && t[1] == '-') exp_negative = true;
    if (exp_negative) {
      out = negative ? -0.0 : 0.0;
      return NumberStatus::Ok;
    }
    out = 0;
    return NumberStatus::OutOfRange;
  }
  if (res.ec != std::errc() || res.ptr != q) {
    c.p = s;
    return NumberStatus::Invalid;
  }
  if (!std::isfinite(v)) {
    out = 0;
    return NumberStatus::OutOfRange;
  }
  out = negative ? -v : v;
  return NumberStatus::Ok;
}

bool read_flag(Cursor& c, bool& out) {
  if (c.p < c.end && (*c.p == '0' || *c.p == '1')) {
    out = *c.p == '1';
    ++c.p;
    return true;
  }
  return false;
}

NumberStatus parse_number_exact(std::string_view s, double& out) {
  Cursor c(s);
  skip_ws(c);
  NumberStatus st = read_number(c, out);
  if (st != NumberStatus::Ok) return st;
  skip_ws(c);
  return c.at_end() ? NumberStatus::Ok : NumberStatus::Invalid;
}

std::string ascii_lower(std::string_view s) {
  std::string r(s);
  for (char& ch : r)
    if (ch >= 'A' && ch <= 'Z') ch = static_cast<char>(ch - 'A' + 'a');
  return r;
}

std::string_view trim(std::string_view s) {
  size_t b = 0, e = s.size();
  while (b < e && is_ws(s[b])) ++b;
  while (e > b && is_ws(s[e - 1])) --e;
  return s.substr(b, e - b);
}

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    char x = a[i], y = b[i];
    if (x >= 'A' && x <= 'Z') x = static_cast<char>(x - 'A' + 'a');
    if (y >= 'A' && y <= 'Z') y = static_cast<char>(y - 'A' + 'a');
    if (x != y) return false;
  }
  return true;
}

}  // namespace aniclipart::svg::detail
