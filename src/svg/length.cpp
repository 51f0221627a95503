#include "aniclipart/svg/length.h"

#include <string>

#include "svg/number_lexer.h"

namespace aniclipart::svg {

LengthStatus parse_length(std::string_view text, Length& out) {
  const std::string_view t = detail::trim(text);
  detail::Cursor c(t);
  double v = 0;
  const detail::NumberStatus st = detail::read_number(c, v);
  if (st == detail::NumberStatus::OutOfRange) return LengthStatus::OutOfRange;
  if (st != detail::NumberStatus::Ok) return LengthStatus::Invalid;
  const std::string unit = detail::ascii_lower(std::string_view(c.p, static_cast<size_t>(c.end - c.p)));
  Length l;
  l.value = v;
  if (unit.empty()) l.unit = Length::Unit::None;
  else if (unit == "px") l.unit = Length::Unit::Px;
  else if (unit == "pt") l.unit = Length::Unit::Pt;
  else if (unit == "pc") l.unit = Length::Unit::Pc;
  else if (unit == "in") l.unit = Length::Unit::In;
  else if (unit == "cm") l.unit = Length::Unit::Cm;
  else if (unit == "mm") l.unit = Length::Unit::Mm;
  else if (unit == "em") l.unit = Length::Unit::Em;
  else if (unit == "ex") l.unit = Length::Unit::Ex;
  else if (unit == "%") l.unit = Length::Unit::Percent;
  else return LengthStatus::Invalid;
  out = l;
  return LengthStatus::Ok;
}

double length_to_px(const Length& l, double font_size, double percent_base) {
  switch (l.unit) {
    case Length::Unit::None:
    case Length::Unit::Px: return l.value;
    case Length::Unit::Pt: return l.value * 96.0 / 72.0;
    case Length::Unit::Pc: return l.value * 96.0 / 6.0;
    case Length::Unit::In: return l.value * 96.0;
    case Length::Unit::Cm: return l.value * 96.0 / 2.54;
    case Length::Unit::Mm: return l.value * 96.0 / 25.4;
    case Length::Unit::Em: return l.value * font_size;
    case Length::Unit::Ex: return l.value * font_size / 2.0;
    case Length::Unit::Percent: return l.value / 100.0 * percent_base;
  }
  return l.value;
}

}  // namespace aniclipart::svg
