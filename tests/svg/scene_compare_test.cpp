#include "aniclipart/svg/scene_compare.h"

#include <gtest/gtest.h>

using namespace aniclipart::svg;

TEST(scenes_equal, reports_the_first_difference) {
  Scene a;
  a.width = 10;
  a.height = 10;
  Path p;
  p.contours.push_back(Contour{{{1, 2}, {3, 4}, {5, 6}, {7, 8}}, false});
  a.paths.push_back(p);
  Scene b = a;
  std::string d;
  EXPECT_TRUE(scenes_equal(a, b, &d));
  b.paths[0].contours[0].points[2].y = 6.5;
  EXPECT_FALSE(scenes_equal(a, b, &d));
  EXPECT_EQ(d, "paths[0].contours[0].points[2].y: 6 vs 6.5");
  b = a;
  b.paths[0].stroke.gradient.stops.push_back({});
  EXPECT_FALSE(scenes_equal(a, b, &d));
  EXPECT_EQ(d, "paths[0].stroke.gradient.stops.size: 0 vs 1");
  b = a;
  b.opacity_groups.push_back({});
  EXPECT_FALSE(scenes_equal(a, b, nullptr));
}
