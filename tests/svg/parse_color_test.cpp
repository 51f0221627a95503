#include "aniclipart/svg/parse_color.h"

#include <gtest/gtest.h>

using namespace aniclipart::svg;

namespace {
float b(int v) { return static_cast<float>(v / 255.0); }
Rgba col(const char* s) {
  const auto c = parse_color(s);
  EXPECT_TRUE(c.has_value()) << s;
  return c.value_or(Rgba{-1, -1, -1, -1});
}
}  // namespace

TEST(parse_color, hex_forms) {
  EXPECT_EQ(col("#abc"), (Rgba{b(0xaa), b(0xbb), b(0xcc), 1}));
  EXPECT_EQ(col("#abcd"), (Rgba{b(0xaa), b(0xbb), b(0xcc), b(0xdd)}));
  EXPECT_EQ(col("#0a1B2c"), (Rgba{b(0x0a), b(0x1b), b(0x2c), 1}));
  EXPECT_EQ(col("#0a1b2c80"), (Rgba{b(0x0a), b(0x1b), b(0x2c), b(0x80)}));
  EXPECT_EQ(col("  #FFF  "), (Rgba{1, 1, 1, 1}));
  for (const char* bad : {"#", "#ab", "#abcde", "#abcdefabc", "#ggg", "#12345678901234567890"})
    EXPECT_FALSE(parse_color(bad).has_value()) << bad;
}

TEST(parse_color, rgb_with_integers_percentages_and_alpha) {
  EXPECT_EQ(col("rgb(255, 0, 128)"), (Rgba{1, 0, b(128), 1}));
  EXPECT_EQ(col("rgb(300,-5,0)"), (Rgba{1, 0, 0, 1}));  // clamped
  EXPECT_EQ(col("rgb(10%, 50%, 100%)"), (Rgba{0.1f, 0.5f, 1, 1}));
  EXPECT_EQ(col("rgba(0,0,0,0.25)"), (Rgba{0, 0, 0, 0.25f}));
  EXPECT_EQ(col("rgba(0,0,0,50%)"), (Rgba{0, 0, 0, 0.5f}));
  EXPECT_EQ(col("rgb(1 2 3 / 0.5)"), (Rgba{b(1), b(2), b(3), 0.5f}));
  EXPECT_EQ(col("RGB(1,2,3)"), (Rgba{b(1), b(2), b(3), 1}));
  EXPECT_FALSE(parse_color("rgb(1,2)").has_value());
  EXPECT_FALSE(parse_color("rgb(1%,2,3)").has_value());  // mixed forms
  EXPECT_FALSE(parse_color("rgb(1,2,3").has_value());
}

TEST(parse_color, hsl_and_hsla) {
  EXPECT_EQ(col("hsl(0, 100%, 50%)"), (Rgba{1, 0, 0, 1}));
  EXPECT_EQ(col("hsl(120, 100%, 50%)"), (Rgba{0, 1, 0, 1}));
  EXPECT_EQ(col("hsl(240, 100%, 25%)"), (Rgba{0, 0, 0.5f, 1}));
  EXPECT_EQ(col("hsl(0, 0%, 100%)"), (Rgba{1, 1, 1, 1}));
  const Rgba c = col("hsla(-120, 100%, 50%, 0.5)");  // -120 = 240: blue
  EXPECT_EQ(c, (Rgba{0, 0, 1, 0.5f}));
  EXPECT_FALSE(parse_color("hsl(0, 100, 50)").has_value());
}

TEST(parse_color, named_colours_case_insensitive) {
  EXPECT_EQ(col("red"), (Rgba{1, 0, 0, 1}));
  EXPECT_EQ(col("Navy"), (Rgba{0, 0, b(128), 1}));
  EXPECT_EQ(col("LightGoldenRodYellow"), (Rgba{b(250), b(250), b(210), 1}));
  EXPECT_EQ(col("rebeccapurple"), (Rgba{b(0x66), b(0x33), b(0x99), 1}));
  EXPECT_EQ(col("yellowgreen"), (Rgba{b(0x9a), b(0xcd), b(0x32), 1}));
  EXPECT_EQ(col("aliceblue"), (Rgba{b(0xf0), b(0xf8), b(0xff), 1}));
  EXPECT_EQ(col("darkslategrey"), col("darkslategray"));
  EXPECT_EQ(col("transparent"), (Rgba{0, 0, 0, 0}));
  EXPECT_FALSE(parse_color("notacolor").has_value());
  EXPECT_FALSE(parse_color("none").has_value());
  EXPECT_FALSE(parse_color("currentColor").has_value());
  EXPECT_FALSE(parse_color("").has_value());
}

TEST(named_color, exactly_the_css_names) {
  // The 147 SVG names + rebeccapurple; a handful at the alphabet's edges and the grey/gray pairs.
  for (const char* n : {"aliceblue", "antiquewhite", "aqua", "whitesmoke", "yellow", "yellowgreen", "gray", "grey",
                        "lightslategray", "lightslategrey", "dimgrey", "mediumspringgreen", "papayawhip"})
    EXPECT_TRUE(named_color(n).has_value()) << n;
  for (const char* n : {"Red", "reds", "lightred", "darkyellow", ""}) EXPECT_FALSE(named_color(n).has_value()) << n;
}
