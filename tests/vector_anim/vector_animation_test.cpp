#include "aniclipart/vector_anim/vector_animation.h"

#include <gtest/gtest.h>

#include "aniclipart/core/error.h"
#include "test_animations.h"

namespace aniclipart::vector_anim {
namespace {

svg::Scene two_paths() {
  svg::Scene s;
  s.width = 10;
  s.height = 10;
  for (int i = 0; i < 2; ++i) {
    svg::Path p;
    p.id = i ? "arm" : "body";
    p.contours.push_back({{{0, 0}, {1, 0}, {2, 0}, {3, 1}}, true});
    p.fill.kind = svg::Paint::Kind::Solid;
    s.paths.push_back(p);
  }
  return s;
}

ErrorKind kind_of(const VectorAnimation& a) {
  try {
    validate_animation(a);
  } catch (const Error& e) {
    return e.kind();
  }
  return ErrorKind::Internal;
}

TEST(validate_animation, accepts_frames_that_differ_only_in_points) {
  VectorAnimation a{{two_paths(), two_paths()}, 12, std::nullopt};
  a.frames[1].paths[1].contours[0].points[2] = {5, 5};
  EXPECT_NO_THROW(validate_animation(a));
  EXPECT_DOUBLE_EQ(duration_seconds(a), 2.0 / 12);
}

TEST(validate_animation, rejects_no_frames_and_bad_fps) {
  EXPECT_EQ(kind_of(VectorAnimation{}), ErrorKind::Usage);
  EXPECT_EQ(kind_of(VectorAnimation{{two_paths()}, 0, std::nullopt}), ErrorKind::Usage);
  EXPECT_EQ(kind_of(VectorAnimation{{two_paths()}, std::nan(""), std::nullopt}), ErrorKind::Usage);
}

TEST(validate_animation, names_the_first_point_count_mismatch) {
  VectorAnimation a{{two_paths(), two_paths(), two_paths()}, 8, std::nullopt};
  a.frames[2].paths[1].contours[0].points.resize(7);
  a.frames[2].paths[1].contours[0].points[6] = {1, 1};
  const std::string msg = test::error_of([&] { validate_animation(a); });
  EXPECT_NE(msg.find("frame 2, path 1 (id \"arm\"), contour 0: 7 points, frame 0 has 4"), std::string::npos) << msg;
  EXPECT_EQ(kind_of(a), ErrorKind::Usage);
}

TEST(validate_animation, names_path_count_paint_kind_and_closed_mismatches) {
  VectorAnimation a{{two_paths(), two_paths()}, 8, std::nullopt};
  a.frames[1].paths.pop_back();
  EXPECT_NE(test::error_of([&] { validate_animation(a); }).find("frame 1: 1 paths, frame 0 has 2"), std::string::npos);
  a.frames[1] = two_paths();
  a.frames[1].paths[0].stroke.kind = svg::Paint::Kind::Solid;
  EXPECT_NE(test::error_of([&] { validate_animation(a); }).find("stroke is solid, frame 0 has none"),
            std::string::npos);
  a.frames[1] = two_paths();
  a.frames[1].paths[0].contours[0].closed = false;
  EXPECT_NE(test::error_of([&] { validate_animation(a); }).find("closed flag"), std::string::npos);
  a.frames[1] = two_paths();
  a.frames[1].width = 11;
  EXPECT_NE(test::error_of([&] { validate_animation(a); }).find("frame 1: canvas 11x10"), std::string::npos);
}

}  // namespace
}  // namespace aniclipart::vector_anim
