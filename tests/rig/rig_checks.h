// Checks shared by the rigging tests: every point bound, mesh quality bounds, keypoints are vertices.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "aniclipart/core/error.h"
#include "aniclipart/rig/rig.h"
#include "aniclipart/rig/rig_json.h"
#include "aniclipart/rig/triangulate.h"

namespace aniclipart::test {

/// Replaces the first `from` in the rig.json `text` with `to` and expects rig_from_json(…, `source`)
/// to refuse it as bad input whose message names `source` and contains `fragment`.
inline void expect_rig_json_refused(const std::string& text, const std::string& from, const std::string& to,
                                    const std::string& source, const std::string& fragment) {
  std::string edited = text;
  const size_t at = edited.find(from);
  ASSERT_NE(at, std::string::npos) << from;
  edited.replace(at, from.size(), to);
  try {
    rig::rig_from_json(edited, source);
    ADD_FAILURE() << "accepted " << to;
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::BadInput) << e.what();
    EXPECT_NE(std::string(e.what()).find(source), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

/// Expects `r` to be a valid rig of `s`: one binding per point (of the scene when `same_points`),
/// every binding reproducing its point, every triangle within the quality bounds, keypoints at their
/// mesh vertices. Returns the number of failed checks (0 = valid) so callers can count.
inline int rig_problems(const svg::Scene& s, const rig::Rig& r, const rig::RigOptions& o, bool same_points = true,
                        std::string* why = nullptr) {
  int bad = 0;
  auto fail = [&](const std::string& m) {
    if (why && why->empty()) *why = m;
    ++bad;
  };
  size_t npts = 0;
  for (const auto& c : r.contours) npts += c.points.size();
  if (r.bindings.size() != npts) fail("binding count differs from point count");
  if (same_points) {
    size_t scene_pts = 0;
    for (const auto& p : s.paths) scene_pts += p.point_count();
    if (scene_pts != npts) fail("rig points differ from scene points");
  }
  size_t k = 0;
  for (const auto& c : r.contours)
    for (const auto& p : c.points) {
      if (k >= r.bindings.size()) break;
      const auto& b = r.bindings[k++];
      if (b.layer < 0 || b.layer >= static_cast<int>(r.layers.size()) || b.triangle < 0 ||
          b.triangle >= static_cast<int>(r.layers[b.layer].mesh.triangles.size())) {
        fail("unbound point");
        continue;
      }
      const svg::Vec2 q = rig::bound_position(r.layers[b.layer].mesh, b);
      if (svg::length(q - p) > 1e-6) fail("binding does not reproduce its point");
      if (std::min({b.weights[0], b.weights[1], b.weights[2]}) < -1e-6) fail("negative barycentric weight");
    }
  for (const auto& l : r.layers) {
    const auto& m = l.mesh;
    if (m.triangles.empty()) fail("empty mesh");
    for (int t = 0; t < static_cast<int>(m.triangles.size()); ++t) {
      if (rig::triangle_area(m, t) > o.max_area * (1 + 1e-9)) fail("triangle area above max_area");
      if (rig::triangle_min_angle(m, t) < o.min_angle - 1e-6) {
        fail("triangle angle below min_angle: " + std::to_string(rig::triangle_min_angle(m, t)));
      }
    }
    if (l.keypoint_indices.size() != l.keypoint_vertices.size()) fail("keypoint_vertices size");
    for (size_t i = 0; i < l.keypoint_indices.size() && i < l.keypoint_vertices.size(); ++i) {
      const int v = l.keypoint_vertices[i];
      if (v < 0 || v >= static_cast<int>(m.vertices.size()) ||
          svg::length(m.vertices[v] - r.keypoints[l.keypoint_indices[i]]) > 1e-9)
        fail("keypoint is not a mesh vertex");
    }
  }
  for (const auto& b : r.bones)
    if (b[0] < 0 || b[1] < 0 || b[0] >= static_cast<int>(r.keypoints.size()) ||
        b[1] >= static_cast<int>(r.keypoints.size()))
      fail("bone index out of range");
  return bad;
}

inline void expect_valid_rig(const svg::Scene& s, const rig::Rig& r, const rig::RigOptions& o, bool same_points = true) {
  std::string why;
  EXPECT_EQ(rig_problems(s, r, o, same_points, &why), 0) << why;
}

}  // namespace aniclipart::test
