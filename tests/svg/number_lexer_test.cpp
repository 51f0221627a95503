#include "svg/number_lexer.h"

#include <gtest/gtest.h>

using namespace aniclipart::svg::detail;

TEST(read_number, svg_number_grammar) {
  struct Case {
    const char* text;
    double value;
    size_t consumed;
  } cases[] = {{"1", 1, 1},         {"-1.5", -1.5, 4},   {"+.5", 0.5, 3},   {"1.5.5", 1.5, 3}, {"1e3", 1000, 3},
               {"1E-3x", 0.001, 4}, {"1em", 1, 1},       {"1e+2", 100, 4},  {"2.", 2, 1},      {"007", 7, 3},
               {"-0", -0.0, 2},     {"1e-400", 0, 6}};
  for (const Case& c : cases) {
    Cursor cur(c.text);
    double v = -99;
    EXPECT_EQ(read_number(cur, v), NumberStatus::Ok) << c.text;
    EXPECT_EQ(v, c.value) << c.text;
    EXPECT_EQ(static_cast<size_t>(cur.p - c.text), c.consumed) << c.text;
  }
}

TEST(read_number, invalid_leaves_cursor_and_overflow_is_out_of_range) {
  for (const char* bad : {"", ".", "-", "+.", "e5", "x1", "in"}) {
    Cursor cur(bad);
    double v = 0;
    EXPECT_EQ(read_number(cur, v), NumberStatus::Invalid) << bad;
    EXPECT_EQ(cur.p, bad) << bad;
  }
  for (const char* huge : {"1e309", "-1e400", "NaN", "inf", "-Infinity", "+nan"}) {
    Cursor cur(huge);
    double v = 5;
    EXPECT_EQ(read_number(cur, v), NumberStatus::OutOfRange) << huge;
    EXPECT_EQ(v, 0) << huge;
  }
}

TEST(read_flag, single_characters) {
  Cursor c("102");
  bool f = false;
  EXPECT_TRUE(read_flag(c, f));
  EXPECT_TRUE(f);
  EXPECT_TRUE(read_flag(c, f));
  EXPECT_FALSE(f);
  EXPECT_FALSE(read_flag(c, f));
}

TEST(skip_comma_ws, at_most_one_comma) {
  Cursor c(" , ,1");
  EXPECT_TRUE(skip_comma_ws(c));
  EXPECT_EQ(c.peek(), ',');
}

TEST(round_to_float, single_precision_like_librsvg) {
  EXPECT_EQ(round_to_float(10.0000001), 10.0);
  EXPECT_GT(round_to_float(10.0000005), 10.0);
}
