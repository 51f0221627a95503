#include "aniclipart/svg/length.h"

#include <gtest/gtest.h>

using namespace aniclipart::svg;

namespace {
double px(const char* s, double font = 12, double base = 200) {
  Length l;
  EXPECT_EQ(parse_length(s, l), LengthStatus::Ok) << s;
  return length_to_px(l, font, base);
}
}  // namespace

TEST(parse_length, every_unit_at_96_dpi) {
  EXPECT_DOUBLE_EQ(px("10"), 10);
  EXPECT_DOUBLE_EQ(px("10px"), 10);
  EXPECT_DOUBLE_EQ(px("72pt"), 96);
  EXPECT_DOUBLE_EQ(px("1pc"), 16);
  EXPECT_DOUBLE_EQ(px("1in"), 96);
  EXPECT_DOUBLE_EQ(px("2.54cm"), 96);
  EXPECT_DOUBLE_EQ(px("25.4mm"), 96);
  EXPECT_DOUBLE_EQ(px("2em", 20), 40);
  EXPECT_DOUBLE_EQ(px("2ex", 20), 20);
  EXPECT_DOUBLE_EQ(px("25%"), 50);
  EXPECT_DOUBLE_EQ(px(" 1.5E1PX "), 15);
}

TEST(parse_length, invalid_and_out_of_range) {
  Length l;
  EXPECT_EQ(parse_length("", l), LengthStatus::Invalid);
  EXPECT_EQ(parse_length("px", l), LengthStatus::Invalid);
  EXPECT_EQ(parse_length("10 px", l), LengthStatus::Invalid);
  EXPECT_EQ(parse_length("10qq", l), LengthStatus::Invalid);
  EXPECT_EQ(parse_length("NaN", l), LengthStatus::OutOfRange);
  EXPECT_EQ(parse_length("inf", l), LengthStatus::OutOfRange);
  EXPECT_EQ(parse_length("1e999", l), LengthStatus::OutOfRange);
}
