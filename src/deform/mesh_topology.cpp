// mesh_topology: edges with (l, r) neighbours in face order, and connected components.
#include "mesh_topology.h"

#include <algorithm>
#include <numeric>
#include <utility>

#include "aniclipart/core/error.h"

namespace aniclipart::deform {

MeshTopology mesh_topology(const int64_t* f, int64_t nf, int64_t num_vertices) {
  std::vector<std::pair<std::pair<int64_t, int64_t>, int64_t>> half;  // ((i, j), third), in face order
  half.reserve(3 * nf);
  std::vector<char> used(num_vertices, 0);
  for (int64_t t = 0; t < nf; ++t) {
    const int64_t a = f[3 * t], b = f[3 * t + 1], c = f[3 * t + 2];
    for (int64_t v : {a, b, c})
      ANICLIPART_CHECK(v >= 0 && v < num_vertices, "face ", t, " has vertex index ", v, " outside [0, ",
                       num_vertices, ")");
    ANICLIPART_CHECK(a != b && b != c && a != c, "face ", t, " repeats a vertex");
    used[a] = used[b] = used[c] = 1;
    const int64_t tri[3] = {a, b, c};
    for (int k = 0; k < 3; ++k) {
      int64_t i = tri[k], j = tri[(k + 1) % 3];
      if (i > j) std::swap(i, j);
      half.push_back({{i, j}, tri[(k + 2) % 3]});
    }
  }
  for (int64_t v = 0; v < num_vertices; ++v)
    ANICLIPART_CHECK(used[v], "vertex ", v, " is not used by any face");
  // Stable sort keeps face order among the faces of one edge: first is l, second is r.
  std::stable_sort(half.begin(), half.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
  MeshTopology topo;
  for (size_t k = 0; k < half.size(); ++k) {
    if (k == 0 || half[k].first != half[k - 1].first) {
      MeshEdge e;
      e.i = half[k].first.first, e.j = half[k].first.second, e.l = half[k].second;
      topo.edges.push_back(e);
    } else if (topo.edges.back().r < 0) {
      topo.edges.back().r = half[k].second;
    }
  }
  // Components by union-find over the edges.
  std::vector<int64_t> parent(num_vertices);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int64_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (const auto& e : topo.edges) parent[find(e.i)] = find(e.j);
  topo.component.assign(num_vertices, -1);
  std::vector<int> id(num_vertices, -1);
  for (int64_t v = 0; v < num_vertices; ++v) {
    const int64_t root = find(v);
    if (id[root] < 0) id[root] = topo.num_components++;
    topo.component[v] = id[root];
  }
  return topo;
}

}  // namespace aniclipart::deform
