// Hand-made clipart scenes for the rigging tests (no SVG parser involved), canvas pixels.
#pragma once

#include <cmath>
#include <vector>

#include "aniclipart/rig/rig.h"
#include "raster/scene_builders.h"

namespace aniclipart::test {

/// A rectangle of half-width `hw` around the segment a–b, as a closed polygon contour.
inline svg::Contour capsule(svg::Vec2 a, svg::Vec2 b, double hw) {
  const svg::Vec2 d = b - a;
  const double l = svg::length(d);
  const svg::Vec2 n{-d.y / l * hw, d.x / l * hw};
  const svg::Vec2 e{d.x / l * hw, d.y / l * hw};
  return polygon_contour({a - e + n, b + e + n, b + e - n, a - e - n});
}

/// The 13 joints of AniClipart's merged-UniPose layout for a standing figure.
inline std::vector<svg::Vec2> human_joints() {
  return {{128, 50},  {108, 80},  {148, 80},  {95, 115}, {161, 115}, {88, 148}, {168, 148},
          {115, 150}, {141, 150}, {112, 190}, {144, 190}, {110, 228}, {146, 228}};
}

/// The standard 14 bones of that layout (reference-implementation.md §6.2).
inline std::vector<std::array<int, 2>> human_bones() {
  return {{11, 9}, {9, 7}, {12, 10}, {10, 8}, {7, 8}, {1, 7}, {2, 8}, {1, 2}, {1, 3}, {2, 4}, {3, 5}, {4, 6}, {0, 1}, {0, 2}};
}

/// A human figure: head, torso, two arms and two legs, each limb two capsules (separate paths).
inline svg::Scene human_scene() {
  const auto j = human_joints();
  std::vector<svg::Path> paths;
  auto add = [&](svg::Contour c, float r, float g, float b) { paths.push_back(filled(std::move(c), solid(r, g, b))); };
  add(polygon_contour({{104, 74}, {152, 74}, {146, 158}, {110, 158}}), 0.2f, 0.4f, 0.8f);  // torso
  add(circle_contour(128, 48, 17), 0.9f, 0.7f, 0.5f);                                       // head
  add(capsule(j[1], j[3], 6), 0.2f, 0.4f, 0.8f);
  add(capsule(j[3], j[5], 5), 0.9f, 0.7f, 0.5f);
  add(capsule(j[2], j[4], 6), 0.2f, 0.4f, 0.8f);
  add(capsule(j[4], j[6], 5), 0.9f, 0.7f, 0.5f);
  add(capsule(j[7], j[9], 8), 0.1f, 0.1f, 0.3f);
  add(capsule(j[9], j[11], 7), 0.1f, 0.1f, 0.3f);
  add(capsule(j[8], j[10], 8), 0.1f, 0.1f, 0.3f);
  add(capsule(j[10], j[12], 7), 0.1f, 0.1f, 0.3f);
  return scene_of(256, 256, std::move(paths));
}

/// A four-legged animal with a tail and a head: 9 keypoints, 8 bones.
inline std::vector<svg::Vec2> animal_joints() {
  return {{80, 120}, {170, 120}, {210, 95}, {75, 170}, {95, 170}, {160, 170}, {180, 170}, {40, 100}, {125, 118}};
}
inline std::vector<std::array<int, 2>> animal_bones() {
  return {{0, 8}, {8, 1}, {1, 2}, {0, 3}, {0, 4}, {1, 5}, {1, 6}, {0, 7}};
}
inline svg::Scene animal_scene() {
  std::vector<svg::Path> paths;
  auto add = [&](svg::Contour c) { paths.push_back(filled(std::move(c), solid(0.6f, 0.4f, 0.2f))); };
  add(polygon_contour({{65, 100}, {185, 100}, {190, 140}, {60, 140}}));  // body
  add(circle_contour(212, 92, 16));                                        // head
  add(capsule({180, 110}, {205, 95}, 7));                                  // neck
  add(capsule({75, 130}, {75, 182}, 6));
  add(capsule({97, 130}, {95, 182}, 6));
  add(capsule({160, 130}, {160, 182}, 6));
  add(capsule({182, 130}, {180, 182}, 6));
  add(capsule({65, 110}, {32, 92}, 4));  // tail
  return scene_of(256, 256, std::move(paths));
}

}  // namespace aniclipart::test
