// Lexing of SVG's micro-syntaxes: numbers (compact forms such as "1.5.5", "-1e-3"), arc flags,
// whitespace and comma-whitespace separators. Internal to the svg module.
#pragma once

#include <string>
#include <string_view>

namespace aniclipart::svg::detail {

/// What reading one number found.
enum class NumberStatus { Ok, Invalid, OutOfRange };

/// A read position over a string view.
struct Cursor {
  const char* p;
  const char* end;
  explicit Cursor(std::string_view s) : p(s.data()), end(s.data() + s.size()) {}
  bool at_end() const { return p >= end; }
  char peek() const { return p < end ? *p : '\0'; }
};

/// True for the four XML whitespace characters.
inline bool is_ws(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f'; }

/// Skips whitespace; returns true when something was skipped.
bool skip_ws(Cursor& c);

/// Skips whitespace, at most one comma, whitespace. Returns true when a comma was skipped.
bool skip_comma_ws(Cursor& c);

/// Reads an SVG/CSS number (sign, digits, fraction, exponent) at the cursor. On Ok advances past
/// it; on Invalid leaves the cursor where it was; on OutOfRange (overflow to ±inf, or the words
/// NaN / Inf / Infinity) advances past it and sets `out` to 0. Never produces NaN or infinity.
NumberStatus read_number(Cursor& c, double& out);

/// Reads one arc flag character '0' or '1' (flags may be packed without separators).
bool read_flag(Cursor& c, bool& out);

/// Parses a whole string as one number with optional surrounding whitespace.
NumberStatus parse_number_exact(std::string_view s, double& out);

/// Lower-cases ASCII letters.
std::string ascii_lower(std::string_view s);

/// Trims XML whitespace at both ends.
std::string_view trim(std::string_view s);

/// Case-insensitive ASCII equality.
bool iequals(std::string_view a, std::string_view b);

/// Rounds through single precision, as librsvg's CSS length parser stores lengths as f32.
inline double round_to_float(double v) { return static_cast<double>(static_cast<float>(v)); }

}  // namespace aniclipart::svg::detail
