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

/// A figure drawn as overlapping filled shapes: a disc head and capsules between joints. Joints in
/// the 13-point order (head centre, shoulders, elbows, wrists, hips, knees, ankles); the torso is
/// the quadrilateral shoulders–hips widened by `torso_pad`.
inline svg::Scene figure_scene(const std::vector<svg::Vec2>& j, double head_r, double limb_hw, double torso_pad) {
  std::vector<svg::Path> paths;
  auto add = [&](svg::Contour c) { paths.push_back(filled(std::move(c), solid(0.3f, 0.3f, 0.6f))); };
  const svg::Vec2 px{torso_pad, 0};
  add(polygon_contour({j[1] - px, j[2] + px, j[8] + px, j[7] - px}));
  add(circle_contour(j[0].x, j[0].y, head_r));
  add(capsule(0.5 * (j[1] + j[2]), j[0], limb_hw));  // neck
  for (const auto& [a, b] : std::vector<std::array<int, 2>>{{1, 3}, {3, 5}, {2, 4}, {4, 6}})
    add(capsule(j[a], j[b], limb_hw));
  for (const auto& [a, b] : std::vector<std::array<int, 2>>{{7, 9}, {9, 11}, {8, 10}, {10, 12}})
    add(capsule(j[a], j[b], limb_hw * 1.4));
  return scene_of(256, 256, std::move(paths));
}

/// A stick person's joints: arms from the top of the spine, legs from its bottom.
inline std::vector<svg::Vec2> stick_person_joints() {
  return {{128, 46}, {128, 80}, {128, 80}, {100, 104}, {156, 104}, {74, 128}, {182, 128},
          {128, 140}, {128, 140}, {112, 182}, {144, 182}, {108, 224}, {148, 224}};
}

/// A stick person: a round head and lines of half-width 3 (neck and spine, arms, legs).
inline svg::Scene stick_person_scene() {
  const auto j = stick_person_joints();
  std::vector<svg::Path> paths;
  auto add = [&](svg::Contour c) { paths.push_back(filled(std::move(c), solid(0.1f, 0.1f, 0.1f))); };
  add(circle_contour(j[0].x, j[0].y, 14));
  add(capsule(j[0], j[7], 3));
  for (const auto& [a, b] : std::vector<std::array<int, 2>>{{1, 3}, {3, 5}, {2, 4}, {4, 6}, {7, 9}, {9, 11}, {8, 10}, {10, 12}})
    add(capsule(j[a], j[b], 3));
  return scene_of(256, 256, std::move(paths));
}

/// A person with clearly bent elbows (hands on the hips) and bent knees.
inline std::vector<svg::Vec2> bent_person_joints() {
  return {{128, 44}, {110, 78}, {146, 78}, {80, 100}, {176, 100}, {100, 132}, {156, 132},
          {116, 138}, {140, 138}, {96, 180}, {160, 180}, {112, 224}, {144, 224}};
}

/// A person waving: the right arm (image left) raised over the head, the left one down.
inline std::vector<svg::Vec2> waving_person_joints() {
  return {{128, 60}, {112, 92}, {144, 92}, {86, 70}, {160, 126}, {96, 28}, {166, 160},
          {118, 150}, {138, 150}, {114, 192}, {142, 192}, {112, 232}, {144, 232}};
}

/// A figure sitting, seen from the side: torso up, thighs forward, shins down, both arms forward.
inline svg::Scene sitting_scene() {
  std::vector<svg::Path> paths;
  auto add = [&](svg::Contour c) { paths.push_back(filled(std::move(c), solid(0.2f, 0.5f, 0.3f))); };
  add(circle_contour(100, 56, 16));
  add(capsule({100, 72}, {100, 140}, 14));   // torso
  add(capsule({100, 140}, {160, 140}, 10));  // thighs (one behind the other)
  add(capsule({160, 140}, {160, 200}, 8));   // shins
  add(capsule({100, 90}, {140, 110}, 6));    // arms reaching forward
  return scene_of(256, 256, std::move(paths));
}

/// A snake: a sine-shaped band of half-width 7 across the canvas.
inline svg::Scene snake_scene() {
  std::vector<svg::Vec2> top, bottom;
  for (int i = 0; i <= 60; ++i) {
    const double x = 24 + 208.0 * i / 60, y = 128 + 40 * std::sin(i / 60.0 * 2 * M_PI * 1.5);
    const double dy = 40 * 2 * M_PI * 1.5 / 208 * std::cos(i / 60.0 * 2 * M_PI * 1.5);
    const double n = std::sqrt(1 + dy * dy);
    top.push_back({x + 7 * dy / n, y - 7 / n});
    bottom.push_back({x - 7 * dy / n, y + 7 / n});
  }
  std::vector<svg::Vec2> ring = top;
  for (auto it = bottom.rbegin(); it != bottom.rend(); ++it) ring.push_back(*it);
  std::vector<svg::Path> paths{filled(polygon_contour(ring), solid(0.3f, 0.6f, 0.2f))};
  paths.push_back(filled(circle_contour(232, 128 + 40 * std::sin(3 * M_PI), 11), solid(0.3f, 0.6f, 0.2f)));  // head
  return scene_of(256, 256, std::move(paths));
}

/// Two separate shapes: an L-shaped bar on the left and a cross on the right.
inline svg::Scene two_parts_scene() {
  std::vector<svg::Path> paths;
  auto add = [&](svg::Contour c) { paths.push_back(filled(std::move(c), solid(0.7f, 0.2f, 0.2f))); };
  add(capsule({40, 60}, {40, 200}, 9));
  add(capsule({40, 200}, {100, 200}, 9));
  add(capsule({180, 70}, {180, 190}, 10));
  add(capsule({130, 120}, {230, 120}, 10));
  return scene_of(256, 256, std::move(paths));
}

/// A ring (annulus, even-odd): outer radius 80, inner 50.
inline svg::Scene ring_scene() {
  svg::Path p = filled(circle_contour(128, 128, 80), solid(0.2f, 0.2f, 0.7f));
  svg::Contour hole = circle_contour(128, 128, 50);
  std::reverse(hole.points.begin(), hole.points.end());
  p.contours.push_back(hole);
  p.fill_rule = svg::FillRule::EvenOdd;
  return scene_of(256, 256, {p});
}

}  // namespace aniclipart::test
