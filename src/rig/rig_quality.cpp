// Rig skeleton quality: trees per mesh part, bones inside the mesh, nearest-keypoint distances.
#include "aniclipart/rig/rig_quality.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>

#include "aniclipart/core/error.h"
#include "aniclipart/rig/bind_points.h"
#include "union_find.h"

namespace aniclipart::rig {

namespace {

// Connected component of every vertex of `mesh` (triangles sharing a vertex), numbered 0..C−1.
std::vector<int> vertex_components(const Mesh& mesh, int* count) {
  UnionFind sets(mesh.vertices.size());
  for (const auto& t : mesh.triangles)
    for (int k = 1; k < 3; ++k) sets.unite(t[0], t[k]);
  std::map<int, int> id;
  std::vector<int> comp(mesh.vertices.size(), -1);
  for (size_t v = 0; v < mesh.vertices.size(); ++v) {
    const int r = sets.find(static_cast<int>(v));
    const auto it = id.emplace(r, static_cast<int>(id.size())).first;
    comp[v] = it->second;
  }
  *count = static_cast<int>(id.size());
  return comp;
}

}  // namespace

RigQuality assess_rig(const Rig& rig) {
  RigQuality q;
  q.cycles_allowed = rig.rig_template != "none";
  const int K = static_cast<int>(rig.keypoints.size());
  // Parts: (layer, component) pairs numbered globally; each keypoint's parts.
  std::vector<std::vector<int>> parts_of(K);
  std::vector<int> layer_base;
  int total = 0;
  for (size_t li = 0; li < rig.layers.size(); ++li) {
    const RigLayer& l = rig.layers[li];
    int count = 0;
    const std::vector<int> comp = vertex_components(l.mesh, &count);
    layer_base.push_back(total);
    for (size_t i = 0; i < l.keypoint_indices.size() && i < l.keypoint_vertices.size(); ++i) {
      const int k = l.keypoint_indices[i], v = l.keypoint_vertices[i];
      if (k >= 0 && k < K && v >= 0 && v < static_cast<int>(comp.size())) parts_of[k].push_back(total + comp[v]);
    }
    total += count;
  }
  q.parts = total;
  std::vector<std::vector<int>> members(total);
  for (int k = 0; k < K; ++k)
    for (int p : parts_of[k]) members[p].push_back(k);
  std::vector<std::vector<std::array<int, 2>>> part_bones(total);
  for (const auto& b : rig.bones) {
    if (b[0] < 0 || b[1] < 0 || b[0] >= K || b[1] >= K) {
      ++q.cross_bones;
      continue;
    }
    bool shared = false;
    for (int p : parts_of[b[0]])
      if (std::find(parts_of[b[1]].begin(), parts_of[b[1]].end(), p) != parts_of[b[1]].end()) {
        part_bones[p].push_back(b);
        shared = true;
      }
    if (!shared) {
      ++q.cross_bones;
      q.problems.push_back(str_cat("bone ", b[0], "–", b[1], " joins two mesh parts"));
    }
  }
  for (int p = 0; p < total; ++p) {
    const auto& ks = members[p];
    if (ks.empty()) {
      q.problems.push_back(str_cat("mesh part ", p, " holds no keypoint"));
      continue;
    }
    std::map<int, int> local;
    for (int k : ks) local.emplace(k, static_cast<int>(local.size()));
    UnionFind sets(ks.size());
    bool cycle = false;
    for (const auto& b : part_bones[p]) cycle = !sets.unite(local[b[0]], local[b[1]]) || cycle;
    int roots = 0;
    for (size_t i = 0; i < ks.size(); ++i) roots += sets.find(static_cast<int>(i)) == static_cast<int>(i);
    q.connected_parts += roots == 1;
    q.tree_parts += roots == 1 && !cycle;
    if (roots != 1 || (cycle && !q.cycles_allowed)) {
      q.problems.push_back(str_cat("mesh part ", p, ": its ", ks.size(), " keypoints form ", roots, " piece(s)",
                                   cycle ? " with a cycle" : ""));
    }
  }
  // Bones inside their layer's mesh.
  for (size_t bi = 0; bi < rig.bones.size(); ++bi) {
    const auto& b = rig.bones[bi];
    double frac = 0;
    if (b[0] >= 0 && b[1] >= 0 && b[0] < K && b[1] < K) {
      int layer = -1;
      for (size_t li = 0; li < rig.layers.size() && layer < 0; ++li) {
        const auto& idx = rig.layers[li].keypoint_indices;
        if (std::find(idx.begin(), idx.end(), b[0]) != idx.end() && std::find(idx.begin(), idx.end(), b[1]) != idx.end())
          layer = static_cast<int>(li);
      }
      if (layer < 0 && !rig.layers.empty()) layer = 0;
      const svg::Vec2 a = rig.keypoints[b[0]], c = rig.keypoints[b[1]];
      const int n = std::max(2, static_cast<int>(std::ceil(svg::length(c - a) / 0.1)) + 1);
      std::vector<svg::Vec2> samples;
      for (int s = 0; s < n; ++s) samples.push_back(a + (static_cast<double>(s) / (n - 1)) * (c - a));
      if (layer >= 0) {
        const auto binds = bind_points(rig.layers[layer].mesh, samples, layer);
        int in = 0;
        for (const auto& bd : binds) in += bd.triangle >= 0;
        frac = static_cast<double>(in) / n;
      }
    }
    q.bone_inside.push_back(frac);
    if (frac < 0.75) q.problems.push_back(str_cat("bone ", b[0], "–", b[1], " is only ", std::lround(100 * frac), "% inside the mesh"));
  }
  if (!q.bone_inside.empty()) {
    q.mean_inside = std::accumulate(q.bone_inside.begin(), q.bone_inside.end(), 0.0) / q.bone_inside.size();
    q.min_inside = *std::min_element(q.bone_inside.begin(), q.bone_inside.end());
  }
  return q;
}

double mean_nearest_distance(const std::vector<svg::Vec2>& a, const std::vector<svg::Vec2>& b) {
  if (a.empty()) return 0;
  if (b.empty()) return std::numeric_limits<double>::infinity();
  double sum = 0;
  for (const auto& p : a) {
    double best = std::numeric_limits<double>::infinity();
    for (const auto& r : b) best = std::min(best, svg::length(p - r));
    sum += best;
  }
  return sum / a.size();
}

}  // namespace aniclipart::rig
