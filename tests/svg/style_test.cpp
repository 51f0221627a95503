// The cascade and inheritance as seen through read_svg_string().
#include "svg/style.h"

#include <gtest/gtest.h>

#include "test_util.h"

using namespace aniclipart::svg;
using aniclipart::svg::test::doc;
using aniclipart::svg::test::read;

namespace {
Rgba fill_of(const Scene& s, size_t i = 0) { return s.paths.at(i).fill.color; }
const Rgba kRed{1, 0, 0, 1}, kBlue{0, 0, 1, 1}, kLime{0, 1, 0, 1}, kBlack{0, 0, 0, 1};
}  // namespace

TEST(compute_style, presentation_attribute_loses_to_sheet_and_style_attribute) {
  const Scene s = read(doc("<style>rect{fill:blue}</style>"
                           "<rect width='1' height='1' fill='red'/>"
                           "<rect width='1' height='1' fill='red' style='fill:lime'/>"));
  EXPECT_EQ(fill_of(s, 0), kBlue);
  EXPECT_EQ(fill_of(s, 1), kLime);
}

TEST(compute_style, specificity_then_order) {
  const Scene s = read(doc("<style>#a{fill:red} .c{fill:blue} rect{fill:lime} .d{fill:red} .c{fill:lime}</style>"
                           "<rect id='a' class='c' width='1' height='1'/>"
                           "<rect class='c d' width='1' height='1'/>"));
  EXPECT_EQ(fill_of(s, 0), kRed);   // id beats class
  EXPECT_EQ(fill_of(s, 1), kLime);  // the later .c rule wins over .d
}

TEST(compute_style, important_beats_style_attribute) {
  const Scene s = read(doc("<style>rect{fill:blue !important}</style>"
                           "<rect width='1' height='1' style='fill:red'/>"
                           "<rect width='1' height='1' style='fill:lime !important'/>"));
  EXPECT_EQ(fill_of(s, 0), kBlue);
  EXPECT_EQ(fill_of(s, 1), kLime);
}

TEST(compute_style, inheritance_and_inherit_keyword) {
  const Scene s = read(doc("<g fill='red' stroke='blue' stroke-width='3' opacity='0.5'>"
                           "<rect width='1' height='1'/>"
                           "<g fill='lime'><rect width='1' height='1' stroke='inherit' opacity='inherit'/></g></g>"));
  ASSERT_EQ(s.paths.size(), 2u);
  EXPECT_EQ(fill_of(s, 0), kRed);
  EXPECT_EQ(s.paths[0].stroke.color, kBlue);
  EXPECT_EQ(s.paths[0].stroke_style.width, 3);
  EXPECT_EQ(s.paths[0].opacity, 1);  // opacity is not inherited (it is the group's)
  EXPECT_EQ(fill_of(s, 1), kLime);
  EXPECT_EQ(s.paths[1].stroke.color, kBlue);
}

TEST(compute_style, current_color_uses_the_element_color) {
  const Scene s = read(doc("<g color='red'><rect width='1' height='1' fill='currentColor'/>"
                           "<rect width='1' height='1' color='blue' fill='currentColor' stroke='currentcolor'/></g>"));
  EXPECT_EQ(fill_of(s, 0), kRed);
  EXPECT_EQ(fill_of(s, 1), kBlue);
  EXPECT_EQ(s.paths[1].stroke.color, kBlue);
}

TEST(compute_style, initial_values) {
  const Scene s = read(doc("<rect width='1' height='1'/>"));
  const Path& p = s.paths.at(0);
  EXPECT_EQ(p.fill.kind, Paint::Kind::Solid);
  EXPECT_EQ(p.fill.color, kBlack);
  EXPECT_EQ(p.stroke.kind, Paint::Kind::None);
  EXPECT_EQ(p.fill_rule, FillRule::NonZero);
  EXPECT_EQ(p.stroke_style.width, 1);
  EXPECT_EQ(p.stroke_style.cap, LineCap::Butt);
  EXPECT_EQ(p.stroke_style.join, LineJoin::Miter);
  EXPECT_EQ(p.stroke_style.miter_limit, 4);
  EXPECT_TRUE(p.stroke_style.dashes.empty());
}

TEST(compute_style, every_stroke_property) {
  const Scene s = read(doc("<path d='M0 0L1 1' style='stroke:red;stroke-width:2;stroke-linecap:round;"
                           "stroke-linejoin:bevel;stroke-miterlimit:7;stroke-dasharray:1,2,3;stroke-dashoffset:4;"
                           "stroke-opacity:0.5;fill-opacity:25%;fill-rule:evenodd'/>"));
  const Path& p = s.paths.at(0);
  EXPECT_EQ(p.stroke_style.width, 2);
  EXPECT_EQ(p.stroke_style.cap, LineCap::Round);
  EXPECT_EQ(p.stroke_style.join, LineJoin::Bevel);
  EXPECT_EQ(p.stroke_style.miter_limit, 7);
  EXPECT_EQ(p.stroke_style.dashes, (std::vector<double>{1, 2, 3, 1, 2, 3}));  // odd lists repeat
  EXPECT_EQ(p.stroke_style.dash_offset, 4);
  EXPECT_EQ(p.stroke.opacity, 0.5f);
  EXPECT_EQ(p.fill.opacity, 0.25f);
  EXPECT_EQ(p.fill_rule, FillRule::EvenOdd);
}

TEST(compute_style, zero_dasharray_is_solid_and_invalid_values_are_ignored_with_a_warning) {
  const Scene s = read(doc("<g stroke-width='5'><path d='M0 0L1 1' stroke='red' stroke-dasharray='0 0' "
                           "stroke-width='x' fill='bogus' stroke-linecap='wobbly'/>"
                           "<path d='M0 0L1 1' stroke='red' stroke-width='-1'/></g>"));
  const Path& p = s.paths.at(0);
  EXPECT_TRUE(p.stroke_style.dashes.empty());
  EXPECT_EQ(p.stroke_style.width, 5);    // the invalid value leaves the inherited one
  EXPECT_EQ(p.fill.color, kBlack);       // and the initial one
  EXPECT_EQ(s.warnings.size(), 3u);
  EXPECT_EQ(s.paths.at(1).stroke_style.width, 0);  // a negative width disables the stroke (librsvg, resvg)
}

TEST(compute_style, stroke_width_scales_with_the_transform) {
  const Scene s = read(doc("<g transform='scale(2 8)'><path d='M0 0L1 1' stroke='red' stroke-width='3' "
                           "stroke-dasharray='1 2'/></g>"));
  EXPECT_DOUBLE_EQ(s.paths.at(0).stroke_style.width, 12);  // 3 * sqrt(16)
  EXPECT_EQ(s.paths.at(0).stroke_style.dashes, (std::vector<double>{4, 8}));
}

TEST(parse_paint, forms) {
  using aniclipart::svg::detail::PaintSpec;
  using aniclipart::svg::detail::parse_paint;
  PaintSpec p;
  ASSERT_TRUE(parse_paint("url(#g1)", p));
  EXPECT_EQ(p.kind, PaintSpec::Kind::Url);
  EXPECT_EQ(p.url, "g1");
  EXPECT_FALSE(p.has_fallback);
  ASSERT_TRUE(parse_paint(" url( '#g 2' ) red", p));
  EXPECT_EQ(p.url, "g 2");
  EXPECT_TRUE(p.has_fallback);
  EXPECT_EQ(p.fallback_color, kRed);
  ASSERT_TRUE(parse_paint("url(#a) none", p));
  EXPECT_EQ(p.fallback, PaintSpec::Kind::None);
  ASSERT_TRUE(parse_paint("none", p));
  EXPECT_EQ(p.kind, PaintSpec::Kind::None);
  ASSERT_TRUE(parse_paint("CurrentColor", p));
  EXPECT_EQ(p.kind, PaintSpec::Kind::CurrentColor);
  EXPECT_FALSE(parse_paint("#f00 icc-color(x, 1)", p));  // invalid in librsvg and resvg too
  EXPECT_FALSE(parse_paint("url(#a) bogus", p));
  EXPECT_FALSE(parse_paint("", p));
}
