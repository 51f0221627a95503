// Disjoint sets over 0..n−1 with path halving, for the rig module's graph code (trees per part,
// spanning forests, mesh components). Internal to src/rig.
#pragma once

#include <algorithm>
#include <numeric>
#include <vector>

namespace aniclipart::rig {

struct UnionFind {
  std::vector<int> parent;

  explicit UnionFind(size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }

  /// Adds one element in a set of its own; returns its index.
  int add() {
    parent.push_back(static_cast<int>(parent.size()));
    return parent.back();
  }

  int find(int a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  }

  /// Joins the sets of a and b (the smaller root wins); false when they were one set already.
  bool unite(int a, int b) {
    a = find(a), b = find(b);
    if (a == b) return false;
    parent[std::max(a, b)] = std::min(a, b);
    return true;
  }
};

}  // namespace aniclipart::rig
