// Short-edge collapse of skeleton graphs (reference-implementation.md §6.1), deterministic.
#include "aniclipart/rig/keypoint_collapse.h"

#include <algorithm>
#include <map>
#include <set>

#include "aniclipart/core/error.h"

namespace aniclipart::rig {

SkeletonGraph collapse_short_edges(const SkeletonGraph& graph, double rho, int max_rounds) {
  ANICLIPART_CHECK(rho >= 0, "rho must be ≥ 0, got ", rho);
  std::map<int, svg::Vec2> pos;
  for (size_t i = 0; i < graph.nodes.size(); ++i) pos[static_cast<int>(i)] = graph.nodes[i];
  std::set<std::pair<int, int>> edges;
  for (const auto& e : graph.edges) {
    ANICLIPART_CHECK(e[0] >= 0 && e[1] >= 0 && e[0] < static_cast<int>(graph.nodes.size()) &&
                         e[1] < static_cast<int>(graph.nodes.size()),
                     "edge index out of range");
    if (e[0] != e[1]) edges.insert({std::min(e[0], e[1]), std::max(e[0], e[1])});
  }
  int next_id = static_cast<int>(graph.nodes.size());
  auto degree = [&](int v) {
    int d = 0;
    for (const auto& [a, b] : edges) d += (a == v) + (b == v);
    return d;
  };
  for (int round = 0; round < max_rounds && !edges.empty(); ++round) {
    const std::vector<std::pair<int, int>> snapshot(edges.begin(), edges.end());
    std::vector<double> lengths;
    double mean = 0;
    for (const auto& [a, b] : snapshot) {
      lengths.push_back(svg::length(pos[a] - pos[b]));
      mean += lengths.back();
    }
    mean /= static_cast<double>(snapshot.size());
    const double thresh = rho * mean;
    bool changed = false;
    for (size_t k = 0; k < snapshot.size(); ++k) {
      const auto [a, b] = snapshot[k];
      if (!edges.count({a, b}) || !(lengths[k] < thresh)) continue;
      const int da = degree(a), db = degree(b);
      if (da == 1 && db == 1) continue;  // an isolated bone: keep both ends
      svg::Vec2 p;
      int id;
      if (da >= 3 && db <= 2) {
        p = pos[a], id = a;
      } else if (db >= 3 && da <= 2) {
        p = pos[b], id = b;
      } else if (da == 1 && db == 2) {
        p = pos[a], id = next_id++;
      } else if (da == 2 && db == 1) {
        p = pos[b], id = next_id++;
      } else {  // (2,2) or (≥3,≥3)
        p = 0.5 * (pos[a] + pos[b]), id = next_id++;
      }
      edges.erase({a, b});
      std::vector<std::pair<int, int>> rewired;
      for (auto it = edges.begin(); it != edges.end();) {
        if (it->first == a || it->first == b || it->second == a || it->second == b) {
          const int other = (it->first == a || it->first == b) ? it->second : it->first;
          rewired.push_back({std::min(other, id), std::max(other, id)});
          it = edges.erase(it);
        } else {
          ++it;
        }
      }
      pos.erase(a);
      pos.erase(b);
      pos[id] = p;
      for (const auto& e : rewired)
        if (e.first != e.second) edges.insert(e);
      changed = true;
    }
    if (!changed) break;
  }
  SkeletonGraph out;
  std::map<int, int> index;
  for (const auto& [id, p] : pos) {
    index[id] = static_cast<int>(out.nodes.size());
    out.nodes.push_back(p);
  }
  for (const auto& [a, b] : edges) out.edges.push_back({index[a], index[b]});
  std::sort(out.edges.begin(), out.edges.end());
  return out;
}

}  // namespace aniclipart::rig
