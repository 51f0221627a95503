// Constrained Delaunay meshing with a minimum-angle and maximum-area criterion (CGAL 5.5 Mesh_2).
// CGAL stays in this file. Delaunay_mesh_area_criteria_2 never terminates in 5.5.1, so the area bound
// is a small criterion of our own (rendering-and-geometry.md §5.2).
#include "aniclipart/rig/triangulate.h"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_mesh_face_base_2.h>
#include <CGAL/Delaunay_mesh_size_criteria_2.h>
#include <CGAL/Delaunay_mesh_vertex_base_2.h>
#include <CGAL/Delaunay_mesher_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <queue>

#include "aniclipart/core/error.h"

namespace aniclipart::rig {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
struct VertexInfo {
  int keypoint = -1;  // keypoint index, or -1
  int index = -1;     // output vertex index
};
using Vb0 = CGAL::Delaunay_mesh_vertex_base_2<K>;
using Vb = CGAL::Triangulation_vertex_base_with_info_2<VertexInfo, K, Vb0>;
struct FaceInfo {
  int nesting = -1;
};
using Fb0 = CGAL::Delaunay_mesh_face_base_2<K>;
using Fb1 = CGAL::Triangulation_face_base_with_info_2<FaceInfo, K, Fb0>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb1>;
using CDT = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::Exact_predicates_tag>;

// Minimum angle through sin²(θ_min) like Delaunay_mesh_size_criteria_2, plus a maximum area; the
// quality's second member is normalised (area / max) so that the Quality-only re-check agrees.
class AngleAreaCriteria : public CGAL::Delaunay_mesh_size_criteria_2<CDT> {
 public:
  using Base = CGAL::Delaunay_mesh_size_criteria_2<CDT>;
  using Quality = Base::Quality;
  AngleAreaCriteria(double b, double max_area) : Base(b, 0), max_area_(max_area) {}

  class Is_bad : public Base::Is_bad {
   public:
    Is_bad(double b, double max_area, const CDT::Geom_traits& t) : Base::Is_bad(b, 0, t), max_area_(max_area) {}
    CGAL::Mesh_2::Face_badness operator()(const Quality q) const {
      if (q.second > 1) return CGAL::Mesh_2::IMPERATIVELY_BAD;
      return q.first < this->B ? CGAL::Mesh_2::BAD : CGAL::Mesh_2::NOT_BAD;
    }
    CGAL::Mesh_2::Face_badness operator()(const CDT::Face_handle& fh, Quality& q) const {
      const K::Point_2 &a = fh->vertex(0)->point(), &b = fh->vertex(1)->point(), &c = fh->vertex(2)->point();
      const double area = std::abs(CGAL::to_double(CGAL::area(a, b, c)));
      double e[3] = {CGAL::to_double(CGAL::squared_distance(b, c)), CGAL::to_double(CGAL::squared_distance(c, a)),
                     CGAL::to_double(CGAL::squared_distance(a, b))};
      std::sort(e, e + 3);
      q.first = e[1] * e[2] > 0 ? 4 * area * area / (e[1] * e[2]) : 0;  // sin² of the smallest angle
      q.second = area / max_area_;
      return operator()(q);
    }

   private:
    double max_area_;
  };
  Is_bad is_bad_object() const { return Is_bad(this->bound(), max_area_, this->traits); }

 private:
  double max_area_;
};

// Nesting depth by flood fill across constrained edges: odd depth = inside the domain.
void mark_nesting(CDT& cdt) {
  for (auto f = cdt.all_faces_begin(); f != cdt.all_faces_end(); ++f) f->info().nesting = -1;
  std::queue<std::pair<CDT::Face_handle, int>> border;
  border.push({cdt.infinite_face(), 0});
  while (!border.empty()) {
    auto [start, level] = border.front();
    border.pop();
    if (start->info().nesting != -1) continue;
    std::queue<CDT::Face_handle> q;
    q.push(start);
    start->info().nesting = level;
    while (!q.empty()) {
      CDT::Face_handle f = q.front();
      q.pop();
      for (int i = 0; i < 3; ++i) {
        CDT::Face_handle n = f->neighbor(i);
        if (n->info().nesting != -1) continue;
        if (cdt.is_constrained(CDT::Edge(f, i))) {
          border.push({n, level + 1});
        } else {
          n->info().nesting = level;
          q.push(n);
        }
      }
    }
  }
  for (auto f = cdt.all_faces_begin(); f != cdt.all_faces_end(); ++f)
    f->set_in_domain(!cdt.is_infinite(f) && f->info().nesting % 2 == 1);
}

void insert_ring(CDT& cdt, const std::vector<svg::Vec2>& ring) {
  std::vector<CDT::Vertex_handle> vs;
  for (const auto& p : ring) vs.push_back(cdt.insert(K::Point_2(p.x, p.y)));
  for (size_t i = 0; i < vs.size(); ++i) {
    const auto a = vs[i], b = vs[(i + 1) % vs.size()];
    if (a != b) cdt.insert_constraint(a, b);
  }
}

}  // namespace

Mesh triangulate_outlines(const std::vector<OutlinePolygon>& polygons, const std::vector<svg::Vec2>& keypoints,
                          const TriangulateOptions& options, std::vector<int>* keypoint_vertices) {
  ANICLIPART_CHECK(options.min_angle > 0 && options.min_angle <= 30, "min_angle must be in (0, 30] degrees, got ",
                   options.min_angle);
  ANICLIPART_CHECK(options.max_area > 0 && std::isfinite(options.max_area), "max_area must be positive, got ",
                   options.max_area);
  ANICLIPART_CHECK(!polygons.empty(), "no outline polygon to mesh");
  for (size_t i = 0; i < keypoints.size(); ++i) {
    ANICLIPART_CHECK(std::isfinite(keypoints[i].x) && std::isfinite(keypoints[i].y), "keypoint ", i, " is not finite");
    for (size_t j = 0; j < i; ++j)
      if (svg::length(keypoints[i] - keypoints[j]) < 1e-6)
        throw input_error("", str_cat("keypoints ", j, " and ", i, " coincide at (", keypoints[i].x, ", ",
                                      keypoints[i].y, "); remove one of them"));
    bool inside = false;
    for (const auto& p : polygons) inside = inside || point_in_outline(p, keypoints[i]);
    if (!inside)
      throw input_error("", str_cat("keypoint ", i, " at (", keypoints[i].x, ", ", keypoints[i].y,
                                    ") lies outside the shape's outline"));
  }
  CDT cdt;
  for (const auto& p : polygons) {
    insert_ring(cdt, p.outer);
    for (const auto& h : p.holes) insert_ring(cdt, h);
  }
  std::vector<CDT::Vertex_handle> kv;
  for (size_t k = 0; k < keypoints.size(); ++k) {
    CDT::Vertex_handle v = cdt.insert(K::Point_2(keypoints[k].x, keypoints[k].y));
    if (v->info().keypoint >= 0)
      throw input_error("", str_cat("keypoints ", v->info().keypoint, " and ", k, " fall on the same mesh vertex"));
    v->info().keypoint = static_cast<int>(k);
    kv.push_back(v);
  }
  mark_nesting(cdt);
  const double s = std::sin(options.min_angle * M_PI / 180.0);
  AngleAreaCriteria criteria(s * s, options.max_area);
  CGAL::Delaunay_mesher_2<CDT, AngleAreaCriteria> mesher(cdt, criteria);
  mesher.init(/*domain_specified=*/true);
  while (!mesher.is_refinement_done()) {
    mesher.try_one_step_refine_mesh();
    if (static_cast<long>(cdt.number_of_vertices()) > options.max_vertices)
      throw input_error("", str_cat("mesh refinement exceeded ", options.max_vertices,
                                    " vertices (min angle ", options.min_angle, "°, max area ", options.max_area,
                                    " px²); lower the minimum angle or raise the maximum area"));
  }
  // Output: vertices of in-domain faces in CGAL's (deterministic) vertex order, faces in face order.
  Mesh mesh;
  for (auto v = cdt.finite_vertices_begin(); v != cdt.finite_vertices_end(); ++v) v->info().index = -1;
  for (auto v = cdt.finite_vertices_begin(); v != cdt.finite_vertices_end(); ++v) {
    bool used = v->info().keypoint >= 0;
    if (!used) {
      auto fc = cdt.incident_faces(v), done = fc;
      do {
        used = !cdt.is_infinite(fc) && fc->is_in_domain();
      } while (!used && ++fc != done);
    }
    if (!used) continue;
    v->info().index = static_cast<int>(mesh.vertices.size());
    mesh.vertices.push_back({CGAL::to_double(v->point().x()), CGAL::to_double(v->point().y())});
  }
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    if (!f->is_in_domain()) continue;
    mesh.triangles.push_back({f->vertex(0)->info().index, f->vertex(1)->info().index, f->vertex(2)->info().index});
  }
  if (keypoint_vertices) {
    keypoint_vertices->clear();
    for (const auto& v : kv) keypoint_vertices->push_back(v->info().index);
  }
  return mesh;
}

double triangle_area(const Mesh& mesh, int t) {
  const auto& tri = mesh.triangles[t];
  const svg::Vec2 a = mesh.vertices[tri[0]], b = mesh.vertices[tri[1]], c = mesh.vertices[tri[2]];
  return 0.5 * std::abs(svg::cross(b - a, c - a));
}

double triangle_min_angle(const Mesh& mesh, int t) {
  const auto& tri = mesh.triangles[t];
  double best = 180;
  for (int i = 0; i < 3; ++i) {
    const svg::Vec2 p = mesh.vertices[tri[i]], u = mesh.vertices[tri[(i + 1) % 3]] - p,
                    v = mesh.vertices[tri[(i + 2) % 3]] - p;
    const double ang = std::atan2(std::abs(svg::cross(u, v)), svg::dot(u, v)) * 180.0 / M_PI;
    best = std::min(best, ang);
  }
  return best;
}

}  // namespace aniclipart::rig
