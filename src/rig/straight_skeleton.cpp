// Interior straight skeleton (CGAL 5.5) reduced to its inner bisectors. CGAL stays in this file.
#include "aniclipart/rig/straight_skeleton.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_with_holes_2.h>
#include <CGAL/create_straight_skeleton_from_polygon_with_holes_2.h>

#include <algorithm>
#include <map>
#include <set>

namespace aniclipart::rig {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Polygon = CGAL::Polygon_2<K>;
using PolygonWithHoles = CGAL::Polygon_with_holes_2<K>;

Polygon to_cgal(const std::vector<svg::Vec2>& ring) {
  Polygon p;
  for (const auto& q : ring) p.push_back(K::Point_2(q.x, q.y));
  return p;
}

SkeletonGraph skeleton_of(const PolygonWithHoles& pwh) {
  SkeletonGraph g;
  auto ss = CGAL::create_interior_straight_skeleton_2(pwh, K());
  if (!ss) return g;
  std::map<int, svg::Vec2> nodes;  // CGAL vertex id → position (ascending id order)
  std::set<std::pair<int, int>> edges;
  for (auto h = ss->halfedges_begin(); h != ss->halfedges_end(); ++h) {
    if (!h->is_bisector() || !h->is_inner_bisector()) continue;
    const auto a = h->vertex(), b = h->opposite()->vertex();
    const int ia = static_cast<int>(a->id()), ib = static_cast<int>(b->id());
    if (ia == ib) continue;
    nodes[ia] = {CGAL::to_double(a->point().x()), CGAL::to_double(a->point().y())};
    nodes[ib] = {CGAL::to_double(b->point().x()), CGAL::to_double(b->point().y())};
    edges.insert({std::min(ia, ib), std::max(ia, ib)});
  }
  std::map<int, int> index;
  for (const auto& [id, p] : nodes) {
    index[id] = static_cast<int>(g.nodes.size());
    g.nodes.push_back(p);
  }
  for (const auto& [a, b] : edges) g.edges.push_back({index[a], index[b]});
  std::sort(g.edges.begin(), g.edges.end());
  return g;
}

}  // namespace

SkeletonGraph interior_skeleton(const OutlinePolygon& poly) {
  if (poly.outer.size() < 3) return {};
  Polygon outer = to_cgal(poly.outer);
  if (!outer.is_simple()) return {};
  if (outer.orientation() != CGAL::COUNTERCLOCKWISE) outer.reverse_orientation();
  std::vector<Polygon> holes;
  for (const auto& h : poly.holes) {
    if (h.size() < 3) continue;
    Polygon ph = to_cgal(h);
    if (!ph.is_simple()) continue;
    if (ph.orientation() != CGAL::CLOCKWISE) ph.reverse_orientation();
    // A hole must lie inside the outer ring, and touch neither it nor the holes kept so far (rings
    // simplified one by one can cross; CGAL's straight skeleton may then never finish).
    bool inside = true;
    for (auto v = ph.vertices_begin(); v != ph.vertices_end() && inside; ++v)
      inside = outer.bounded_side(*v) == CGAL::ON_BOUNDED_SIDE;
    auto touches = [&](const Polygon& other) {
      for (auto e = ph.edges_begin(); e != ph.edges_end(); ++e)
        for (auto f = other.edges_begin(); f != other.edges_end(); ++f)
          if (CGAL::do_intersect(*e, *f)) return true;
      return false;
    };
    if (inside) inside = !touches(outer);
    for (size_t k = 0; k < holes.size() && inside; ++k) inside = !touches(holes[k]);
    if (inside) holes.push_back(ph);
  }
  // Try with all holes; on failure drop holes from the last one until the builder succeeds.
  for (size_t keep = holes.size() + 1; keep-- > 0;) {
    PolygonWithHoles pwh(outer);
    for (size_t i = 0; i < keep; ++i) pwh.add_hole(holes[i]);
    SkeletonGraph g = skeleton_of(pwh);
    if (!g.nodes.empty() || keep == 0) return g;
  }
  return {};
}

}  // namespace aniclipart::rig
