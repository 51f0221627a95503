// SVG/CSS lengths with units, resolved to pixels at 96 dpi.
#pragma once

#include <string_view>

namespace aniclipart::svg {

/// A length as written: a number and its unit.
struct Length {
  enum class Unit { None, Px, Pt, Pc, In, Cm, Mm, Em, Ex, Percent };
  double value = 0;
  Unit unit = Unit::None;
};

/// What parse_length() found.
enum class LengthStatus { Ok, Invalid, OutOfRange };

/// Parses "<number>[unit]" with optional surrounding whitespace; units are case-insensitive
/// (px, pt, pc, in, cm, mm, em, ex, %). OutOfRange when the number overflows to infinity.
LengthStatus parse_length(std::string_view text, Length& out);

/// The length in pixels: 96 px per inch, 1 em = `font_size` px, 1 ex = font_size / 2 px (as
/// librsvg), a percentage is of `percent_base` px.
double length_to_px(const Length& l, double font_size, double percent_base);

}  // namespace aniclipart::svg
