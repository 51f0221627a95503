// Gradient resolution through read_svg_string().
#include "svg/gradients.h"

#include <gtest/gtest.h>

#include "test_util.h"

using namespace aniclipart::svg;
using aniclipart::svg::test::doc;
using aniclipart::svg::test::read;

namespace {
const Gradient& fill_gradient(const Scene& s, size_t i = 0) {
  EXPECT_EQ(s.paths.at(i).fill.kind, Paint::Kind::Gradient);
  return s.paths.at(i).fill.gradient;
}
}  // namespace

TEST(resolve_gradient, object_bounding_box_units_by_default) {
  const Scene s = read(doc("<linearGradient id='g'><stop offset='0' stop-color='red'/><stop offset='1' "
                           "stop-color='blue'/></linearGradient><rect x='10' y='20' width='40' height='10' fill='url(#g)'/>"));
  const Gradient& g = fill_gradient(s);
  EXPECT_EQ(g.type, Gradient::Type::Linear);
  EXPECT_EQ(g.id, "g");
  EXPECT_EQ(g.p0, (Vec2{0, 0}));
  EXPECT_EQ(g.p1, (Vec2{1, 0}));  // x2 = 100%
  EXPECT_EQ(g.to_canvas, (Affine{40, 0, 0, 10, 10, 20}));
  ASSERT_EQ(g.stops.size(), 2u);
  EXPECT_EQ(g.stops[1].color, (Rgba{0, 0, 1, 1}));
}

TEST(resolve_gradient, user_space_with_transforms_and_percentages) {
  const Scene s = read(doc("<g transform='translate(5 0)'><linearGradient id='g' gradientUnits='userSpaceOnUse' "
                           "x1='10%' y1='0' x2='50' y2='20' gradientTransform='scale(2)'><stop offset='0'/>"
                           "</linearGradient><rect width='1' height='1' fill='url(#g)'/></g>"));
  const Gradient& g = fill_gradient(s);
  EXPECT_EQ(g.p0, (Vec2{10, 0}));  // 10% of the 100-unit viewport
  EXPECT_EQ(g.p1, (Vec2{50, 20}));
  EXPECT_EQ(g.to_canvas, (Affine{2, 0, 0, 2, 5, 0}));
}

TEST(resolve_gradient, href_inherits_attributes_and_stops) {
  const Scene s = read(doc("<linearGradient id='base' spreadMethod='reflect' gradientUnits='userSpaceOnUse' x1='7'>"
                           "<stop offset='0.2' stop-color='red'/><stop offset='0.1' stop-color='lime'/>"
                           "<stop offset='150%' style='stop-color:blue;stop-opacity:0.5'/></linearGradient>"
                           "<linearGradient id='mid' xlink:href='#base' x2='9'/>"
                           "<radialGradient id='r' href='#mid' cx='3' fr='1'/>"
                           "<rect width='1' height='1' fill='url(#mid)'/><rect width='1' height='1' fill='url(#r)'/>"));
  const Gradient& g = fill_gradient(s, 0);
  EXPECT_EQ(g.id, "mid");
  EXPECT_EQ(g.spread, Spread::Reflect);
  EXPECT_EQ(g.p0.x, 7);
  EXPECT_EQ(g.p1.x, 9);
  ASSERT_EQ(g.stops.size(), 3u);
  EXPECT_EQ(g.stops[0].offset, 0.2);
  EXPECT_EQ(g.stops[1].offset, 0.2);  // made monotone
  EXPECT_EQ(g.stops[2].offset, 1.0);  // clamped
  EXPECT_EQ(g.stops[2].color, (Rgba{0, 0, 1, 0.5f}));
  const Gradient& r = fill_gradient(s, 1);
  EXPECT_EQ(r.type, Gradient::Type::Radial);
  EXPECT_EQ(r.spread, Spread::Reflect);  // common attributes cross types
  EXPECT_EQ(r.center, (Vec2{3, 50}));    // x1/x2 do not; cy defaults to 50% (user space: of 100)
  EXPECT_EQ(r.focal, (Vec2{3, 50}));     // fx, fy default to cx, cy
  EXPECT_EQ(r.focal_radius, 1);
  EXPECT_EQ(r.stops.size(), 3u);
}

TEST(resolve_gradient, stop_colour_from_the_style_sheet_and_current_color) {
  const Scene s = read(doc("<style>.s1{stop-color:lime}</style><linearGradient id='g' color='blue'>"
                           "<stop class='s1' offset='0'/><stop offset='1' stop-color='currentColor' stop-opacity='.25'/>"
                           "</linearGradient><rect width='2' height='2' fill='url(#g)'/>"));
  const Gradient& g = fill_gradient(s);
  EXPECT_EQ(g.stops[0].color, (Rgba{0, 1, 0, 1}));
  EXPECT_EQ(g.stops[1].color, (Rgba{0, 0, 1, 0.25f}));
}

TEST(resolve_gradient, degenerate_empty_and_missing) {
  const Scene s = read(doc("<linearGradient id='nostops'/>"
                           "<linearGradient id='same' x1='0' x2='0'><stop offset='0' stop-color='red'/>"
                           "<stop offset='1' stop-color='lime'/></linearGradient>"
                           "<radialGradient id='r0' r='0'><stop offset='1' stop-color='blue'/></radialGradient>"
                           "<rect width='1' height='1' fill='url(#nostops)'/>"
                           "<rect width='1' height='1' fill='url(#same)'/>"
                           "<rect width='1' height='1' fill='url(#r0)'/>"
                           "<rect width='1' height='1' fill='url(#missing) red'/>"
                           "<rect width='1' height='1' fill='url(#missing)'/>"
                           "<path d='M0 0 L5 0' stroke='url(#same)'/>"));
  ASSERT_EQ(s.paths.size(), 6u);
  EXPECT_EQ(s.paths[0].fill.kind, Paint::Kind::None);
  EXPECT_EQ(s.paths[1].fill.kind, Paint::Kind::Solid);  // x1,y1 = x2,y2: the last stop
  EXPECT_EQ(s.paths[1].fill.color, (Rgba{0, 1, 0, 1}));
  EXPECT_EQ(s.paths[2].fill.color, (Rgba{0, 0, 1, 1}));
  EXPECT_EQ(s.paths[3].fill.color, (Rgba{1, 0, 0, 1}));
  EXPECT_EQ(s.paths[4].fill.kind, Paint::Kind::None);
  EXPECT_EQ(s.paths[5].stroke.kind, Paint::Kind::None);  // objectBoundingBox on a zero-height box
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_NE(s.warnings[0].find("missing"), std::string::npos);
  EXPECT_NE(s.warnings[0].find("2 occurrences"), std::string::npos);
}

TEST(resolve_gradient, bounding_box_units_on_a_flat_box_paint_nothing) {
  const Scene s = read(doc("<linearGradient id='g' x2='0' y2='1'><stop offset='0' stop-color='red'/></linearGradient>"
                           "<path d='M0 0 L5 0' stroke='url(#g)'/>"));
  EXPECT_EQ(s.paths.at(0).stroke.kind, Paint::Kind::None);
}

TEST(resolve_gradient, href_cycles_terminate) {
  const Scene s = read(doc("<linearGradient id='a' href='#b'/><linearGradient id='b' href='#a'/>"
                           "<rect width='1' height='1' fill='url(#a)'/>"));
  EXPECT_EQ(s.paths.at(0).fill.kind, Paint::Kind::None);
  EXPECT_FALSE(s.warnings.empty());
}

TEST(resolve_gradient, bounding_box_under_rotation_is_librsvgs_device_box_mapped_back) {
  // librsvg 2.54 takes the device-space box of the geometry back to user space as an axis-aligned
  // box: for this skewed unit square, x -0.1731..1.1731, y -0.4103..1.4103 (rsvg-convert renders
  // the objectBoundingBox and the equivalent userSpaceOnUse gradient identically only this way).
  const Scene s = read(doc("<radialGradient id='r'><stop offset='0'/></radialGradient>"
                           "<rect width='1' height='1' fill='url(#r)' transform='matrix(80 20 -15 45 35 30)'/>",
                           "width='200' height='200'"));
  const Affine& t = fill_gradient(s).to_canvas;
  const Affine user = Affine{80, 20, -15, 45, 35, 30}.inverse() * t;  // the bbox matrix
  EXPECT_NEAR(user.a, 1.1730769230769231 + 0.17307692307692307, 1e-9);
  EXPECT_NEAR(user.d, 1.4102564102564101 + 0.41025641025641024, 1e-9);
  EXPECT_NEAR(user.e, -0.17307692307692307, 1e-9);
  EXPECT_NEAR(user.f, -0.41025641025641024, 1e-9);
  EXPECT_NEAR(user.b, 0, 1e-9);
  EXPECT_NEAR(user.c, 0, 1e-9);
  // Without rotation or skew the box is the tight user-space box.
  const Scene u = read(doc("<radialGradient id='r'><stop offset='0'/></radialGradient>"
                           "<rect x='2' width='3' height='1' fill='url(#r)' transform='scale(2 3)'/>"));
  EXPECT_EQ(fill_gradient(u).to_canvas, (Affine{6, 0, 0, 3, 4, 0}));
}
