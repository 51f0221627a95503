// filter="url(#…)": the element becomes a filtered group whose Filter holds the primitives in
// canvas pixels and the region as margins around the content; unsupported primitives warn and the
// element is drawn unfiltered.
#include <gtest/gtest.h>

#include "aniclipart/svg/read_svg.h"

using namespace aniclipart;
using namespace aniclipart::svg;

namespace {
Scene read(const std::string& defs, const std::string& body) {
  return read_svg_string("<svg xmlns='http://www.w3.org/2000/svg' width='200' height='200' viewBox='0 0 100 100'>" +
                             defs + body + "</svg>",
                         "t.svg");
}
}  // namespace

TEST(read_svg_filter, a_drop_shadow_is_resolved_to_canvas_pixels) {
  const Scene s = read(
      "<filter id='shadow' x='-20%' y='-20%' width='150%' height='150%'>"
      "<feGaussianBlur in='SourceAlpha' stdDeviation='2 1' result='b'/><feOffset dx='3' dy='4' result='o'/>"
      "<feFlood flood-color='#ff0000' flood-opacity='0.5'/>"
      "<feMerge><feMergeNode in='o'/><feMergeNode in='SourceGraphic'/></feMerge></filter>",
      "<rect x='10' y='10' width='40' height='20' opacity='0.5' filter='url(#shadow)'/>");
  ASSERT_EQ(s.filters.size(), 1u);
  ASSERT_EQ(s.paths.size(), 1u);
  const int g = s.paths[0].opacity_group;
  ASSERT_GE(g, 0);
  EXPECT_EQ(s.opacity_groups[g].filter, 0);
  // The element's opacity moved onto the filtered group (it applies after the filter).
  EXPECT_FLOAT_EQ(s.opacity_groups[g].opacity, 0.5f);
  EXPECT_FLOAT_EQ(s.paths[0].opacity, 1.0f);
  const Filter& f = s.filters[0];
  ASSERT_EQ(f.primitives.size(), 4u);
  const FilterPrimitive& blur = f.primitives[0];
  EXPECT_EQ(blur.type, FilterPrimitive::Type::GaussianBlur);
  EXPECT_EQ(blur.inputs, std::vector<int>{FilterPrimitive::kSourceAlpha});
  EXPECT_DOUBLE_EQ(blur.std_dev_x, 4);  // × 2 (viewBox scale)
  EXPECT_DOUBLE_EQ(blur.std_dev_y, 2);
  EXPECT_EQ(f.primitives[1].inputs, std::vector<int>{0});
  EXPECT_DOUBLE_EQ(f.primitives[1].offset.x, 6);
  EXPECT_DOUBLE_EQ(f.primitives[1].offset.y, 8);
  EXPECT_FLOAT_EQ(f.primitives[2].flood.a, 0.5f);
  EXPECT_EQ(f.primitives[3].inputs, (std::vector<int>{1, FilterPrimitive::kSourceGraphic}));
  EXPECT_TRUE(f.primitives[0].linear_rgb);
  // Region: bbox (10,10)-(50,30) user → x from 10 − 0.2·40 = 2 to 2 + 1.5·40 = 62; canvas ×2.
  EXPECT_DOUBLE_EQ(f.grow_left, 16);
  EXPECT_DOUBLE_EQ(f.grow_right, 2 * (62 - 50));
  EXPECT_DOUBLE_EQ(f.grow_top, 2 * (10 - 6));
  EXPECT_DOUBLE_EQ(f.grow_bottom, 2 * (6 + 30 - 30));
  EXPECT_TRUE(s.warnings.empty());
}

TEST(read_svg_filter, unsupported_primitives_warn_and_draw_the_element_unfiltered) {
  const Scene s = read("<filter id='f'><feTurbulence baseFrequency='0.05'/></filter>",
                       "<rect width='10' height='10' opacity='0.5' filter='url(#f)'/>");
  EXPECT_TRUE(s.filters.empty());
  ASSERT_EQ(s.paths.size(), 1u);
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_NE(s.warnings[0].find("feTurbulence"), std::string::npos);
  EXPECT_FLOAT_EQ(s.paths[0].opacity, 0.5f);  // the element's opacity still applies
}

TEST(read_svg_filter, empty_filters_and_empty_regions_hide_the_element) {
  EXPECT_TRUE(read("<filter id='f'/>", "<rect width='10' height='10' filter='url(#f)'/>").paths.empty());
  EXPECT_TRUE(read("<filter id='f' width='0'><feFlood/></filter>", "<rect width='10' height='10' filter='url(#f)'/>")
                  .paths.empty());
  // objectBoundingBox units on a line (no area): in error, not rendered.
  EXPECT_TRUE(read("<filter id='f'><feFlood/></filter>", "<line x2='10' stroke='black' filter='url(#f)'/>").paths.empty());
}

TEST(read_svg_filter, srgb_and_user_space_units) {
  const Scene s = read("<filter id='f' filterUnits='userSpaceOnUse' x='0' y='0' width='100' height='100' "
                       "color-interpolation-filters='sRGB'><feGaussianBlur stdDeviation='1' x='5' width='10'/></filter>",
                       "<rect x='20' y='20' width='10' height='10' filter='url(#f)'/>");
  ASSERT_EQ(s.filters.size(), 1u);
  const FilterPrimitive& p = s.filters[0].primitives[0];
  EXPECT_FALSE(p.linear_rgb);
  ASSERT_TRUE(p.has_subregion);
  EXPECT_DOUBLE_EQ(p.sub_x0, 10);  // x = 5 user → 10 canvas, relative to the region at 0
  EXPECT_DOUBLE_EQ(p.sub_x1, 30);
  EXPECT_DOUBLE_EQ(s.filters[0].grow_left, 40);
}
