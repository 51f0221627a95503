// Barycentric binding of path points and subdivision of path segments at mesh edges.
#include "aniclipart/rig/bind_points.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "aniclipart/core/error.h"

namespace aniclipart::rig {

namespace {

// A uniform grid over triangle (or edge) bounding boxes.
struct Grid {
  double x0 = 0, y0 = 0, cell = 1;
  int nx = 1, ny = 1;
  std::vector<std::vector<int>> cells;

  void init(double bx0, double by0, double bx1, double by1, size_t items) {
    x0 = bx0, y0 = by0;
    const double w = std::max(bx1 - bx0, 1e-9), h = std::max(by1 - by0, 1e-9);
    cell = std::max(std::sqrt(w * h / std::max<size_t>(items, 1)) * 2, 1e-6);
    nx = std::clamp(static_cast<int>(w / cell) + 1, 1, 2048);
    ny = std::clamp(static_cast<int>(h / cell) + 1, 1, 2048);
    cells.assign(static_cast<size_t>(nx) * ny, {});
  }
  int cx(double x) const { return std::clamp(static_cast<int>(std::floor((x - x0) / cell)), 0, nx - 1); }
  int cy(double y) const { return std::clamp(static_cast<int>(std::floor((y - y0) / cell)), 0, ny - 1); }
  void add(int item, double bx0, double by0, double bx1, double by1) {
    for (int j = cy(by0); j <= cy(by1); ++j)
      for (int i = cx(bx0); i <= cx(bx1); ++i) cells[static_cast<size_t>(j) * nx + i].push_back(item);
  }
};

std::array<double, 3> barycentric(svg::Vec2 p, svg::Vec2 a, svg::Vec2 b, svg::Vec2 c) {
  const svg::Vec2 e1 = b - a, e2 = c - a, d = p - a;
  const double d00 = svg::dot(e1, e1), d01 = svg::dot(e1, e2), d11 = svg::dot(e2, e2), d20 = svg::dot(d, e1),
               d21 = svg::dot(d, e2);
  const double den = d00 * d11 - d01 * d01;
  if (!(std::abs(den) > 0)) return {-1, -1, -1};
  const double b1 = (d11 * d20 - d01 * d21) / den, b2 = (d00 * d21 - d01 * d20) / den;
  return {1 - b1 - b2, b1, b2};
}

double point_segment_distance(svg::Vec2 p, svg::Vec2 a, svg::Vec2 b) {
  const svg::Vec2 ab = b - a;
  const double l2 = svg::dot(ab, ab);
  const double t = l2 > 0 ? std::clamp(svg::dot(p - a, ab) / l2, 0.0, 1.0) : 0.0;
  return svg::length(p - (a + t * ab));
}

svg::Vec2 cubic_at(const svg::Vec2* c, double t) {
  const double u = 1 - t;
  return (u * u * u) * c[0] + (3 * u * u * t) * c[1] + (3 * u * t * t) * c[2] + (t * t * t) * c[3];
}

// Real roots in [0, 1] of a t³ + b t² + c t + d (any degree, by cases), appended to `out`.
void roots01(double a, double b, double c, double d, std::vector<double>& out) {
  const double scale = std::max({std::abs(a), std::abs(b), std::abs(c), std::abs(d)});
  if (scale == 0) return;
  a /= scale, b /= scale, c /= scale, d /= scale;
  std::vector<double> r;
  if (std::abs(a) < 1e-12) {
    if (std::abs(b) < 1e-12) {
      if (std::abs(c) > 1e-12) r.push_back(-d / c);
    } else {
      const double disc = c * c - 4 * b * d;
      if (disc >= 0) {
        const double s = std::sqrt(disc);
        r.push_back((-c + s) / (2 * b));
        r.push_back((-c - s) / (2 * b));
      }
    }
  } else {
    // Depressed cubic via Cardano / trigonometric form.
    const double B = b / a, C = c / a, D = d / a;
    const double p = C - B * B / 3, q = 2 * B * B * B / 27 - B * C / 3 + D;
    const double disc = q * q / 4 + p * p * p / 27;
    if (disc > 0) {
      const double s = std::sqrt(disc);
      r.push_back(std::cbrt(-q / 2 + s) + std::cbrt(-q / 2 - s) - B / 3);
    } else if (p == 0) {
      r.push_back(-B / 3);
    } else {
      const double m = 2 * std::sqrt(-p / 3);
      const double th = std::acos(std::clamp(3 * q / (p * m), -1.0, 1.0)) / 3;
      for (int k = 0; k < 3; ++k) r.push_back(m * std::cos(th - 2 * M_PI * k / 3) - B / 3);
    }
    // Polish with Newton steps on the original polynomial.
    for (double& t : r)
      for (int it = 0; it < 3; ++it) {
        const double f = ((a * t + b) * t + c) * t + d, df = (3 * a * t + 2 * b) * t + c;
        if (std::abs(df) > 1e-14) t -= f / df;
      }
  }
  for (double t : r)
    if (t >= -1e-9 && t <= 1 + 1e-9) out.push_back(std::clamp(t, 0.0, 1.0));
}

// Splits cubic c at parameter t: left into l[0..3], right into r[0..3].
void split_cubic(const svg::Vec2* c, double t, svg::Vec2* l, svg::Vec2* r) {
  const svg::Vec2 p01 = c[0] + t * (c[1] - c[0]), p12 = c[1] + t * (c[2] - c[1]), p23 = c[2] + t * (c[3] - c[2]);
  const svg::Vec2 p012 = p01 + t * (p12 - p01), p123 = p12 + t * (p23 - p12);
  const svg::Vec2 m = p012 + t * (p123 - p012);
  l[0] = c[0], l[1] = p01, l[2] = p012, l[3] = m;
  r[0] = m, r[1] = p123, r[2] = p23, r[3] = c[3];
}

}  // namespace

std::vector<PointBinding> bind_points(const Mesh& mesh, const std::vector<svg::Vec2>& points, int layer,
                                      double tolerance, double snap_distance) {
  std::vector<PointBinding> out(points.size());
  for (auto& b : out) b.layer = layer;
  if (mesh.triangles.empty() || points.empty()) return out;
  double bx0 = std::numeric_limits<double>::infinity(), by0 = bx0, bx1 = -bx0, by1 = -bx0;
  for (const auto& v : mesh.vertices) bx0 = std::min(bx0, v.x), by0 = std::min(by0, v.y), bx1 = std::max(bx1, v.x), by1 = std::max(by1, v.y);
  Grid grid;
  grid.init(bx0, by0, bx1, by1, mesh.triangles.size());
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    const svg::Vec2 a = mesh.vertices[tri[0]], b = mesh.vertices[tri[1]], c = mesh.vertices[tri[2]];
    grid.add(static_cast<int>(t), std::min({a.x, b.x, c.x}), std::min({a.y, b.y, c.y}), std::max({a.x, b.x, c.x}),
             std::max({a.y, b.y, c.y}));
  }
  for (size_t i = 0; i < points.size(); ++i) {
    const svg::Vec2 p = points[i];
    PointBinding& pb = out[i];
    double best = -std::numeric_limits<double>::infinity();
    if (p.x >= bx0 - tolerance && p.x <= bx1 + tolerance && p.y >= by0 - tolerance && p.y <= by1 + tolerance) {
      for (int t : grid.cells[static_cast<size_t>(grid.cy(p.y)) * grid.nx + grid.cx(p.x)]) {
        const auto& tri = mesh.triangles[t];
        const auto w = barycentric(p, mesh.vertices[tri[0]], mesh.vertices[tri[1]], mesh.vertices[tri[2]]);
        const double m = std::min({w[0], w[1], w[2]});
        if (m >= -tolerance && (m > best || (m == best && t < pb.triangle))) {
          best = m;
          pb.triangle = t;
          pb.weights = w;
        }
      }
    }
    if (pb.triangle >= 0 || snap_distance <= 0) continue;
    // Nearest triangle within snap_distance (brute force: this is the rare path).
    double dmin = snap_distance;
    for (size_t t = 0; t < mesh.triangles.size(); ++t) {
      const auto& tri = mesh.triangles[t];
      const svg::Vec2 a = mesh.vertices[tri[0]], b = mesh.vertices[tri[1]], c = mesh.vertices[tri[2]];
      const double d = std::min({point_segment_distance(p, a, b), point_segment_distance(p, b, c),
                                 point_segment_distance(p, c, a)});
      if (d <= dmin) {
        dmin = d;
        auto w = barycentric(p, a, b, c);
        for (double& x : w) x = std::clamp(x, 0.0, 1.0);
        const double s = w[0] + w[1] + w[2];
        for (double& x : w) x /= s;
        pb.triangle = static_cast<int>(t);
        pb.weights = w;
      }
    }
  }
  return out;
}

svg::Vec2 bound_position(const Mesh& mesh, const PointBinding& b) {
  const auto& tri = mesh.triangles.at(b.triangle);
  return b.weights[0] * mesh.vertices[tri[0]] + b.weights[1] * mesh.vertices[tri[1]] +
         b.weights[2] * mesh.vertices[tri[2]];
}

std::vector<svg::Contour> subdivide_at_mesh_edges(const std::vector<svg::Contour>& contours, const Mesh& mesh,
                                                  double min_length) {
  // Unique mesh edges in a grid.
  std::vector<std::array<int, 2>> edges;
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) edges.push_back({std::min(t[k], t[(k + 1) % 3]), std::max(t[k], t[(k + 1) % 3])});
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  if (edges.empty()) return contours;
  double bx0 = std::numeric_limits<double>::infinity(), by0 = bx0, bx1 = -bx0, by1 = -bx0;
  for (const auto& v : mesh.vertices) bx0 = std::min(bx0, v.x), by0 = std::min(by0, v.y), bx1 = std::max(bx1, v.x), by1 = std::max(by1, v.y);
  Grid grid;
  grid.init(bx0, by0, bx1, by1, edges.size());
  for (size_t e = 0; e < edges.size(); ++e) {
    const svg::Vec2 a = mesh.vertices[edges[e][0]], b = mesh.vertices[edges[e][1]];
    grid.add(static_cast<int>(e), std::min(a.x, b.x), std::min(a.y, b.y), std::max(a.x, b.x), std::max(a.y, b.y));
  }
  std::vector<int> stamp(edges.size(), -1);
  int stamp_id = 0;
  std::vector<svg::Contour> out;
  out.reserve(contours.size());
  for (const auto& c : contours) {
    svg::Contour nc;
    nc.closed = c.closed;
    if (c.points.empty()) {
      out.push_back(nc);
      continue;
    }
    nc.points.push_back(c.points[0]);
    for (size_t s = 0; s + 3 < c.points.size(); s += 3) {
      const svg::Vec2* q = &c.points[s];
      double x0 = std::min({q[0].x, q[1].x, q[2].x, q[3].x}), x1 = std::max({q[0].x, q[1].x, q[2].x, q[3].x});
      double y0 = std::min({q[0].y, q[1].y, q[2].y, q[3].y}), y1 = std::max({q[0].y, q[1].y, q[2].y, q[3].y});
      std::vector<double> ts;
      ++stamp_id;
      for (int j = grid.cy(y0); j <= grid.cy(y1); ++j)
        for (int i = grid.cx(x0); i <= grid.cx(x1); ++i)
          for (int e : grid.cells[static_cast<size_t>(j) * grid.nx + i]) {
            if (stamp[e] == stamp_id) continue;
            stamp[e] = stamp_id;
            const svg::Vec2 a = mesh.vertices[edges[e][0]], b = mesh.vertices[edges[e][1]];
            if (std::max(a.x, b.x) < x0 || std::min(a.x, b.x) > x1 || std::max(a.y, b.y) < y0 || std::min(a.y, b.y) > y1)
              continue;
            // Implicit line n·(x − a) = 0 along the curve gives a cubic in t.
            const svg::Vec2 n{-(b.y - a.y), b.x - a.x};
            const double f0 = svg::dot(n, q[0] - a), f1 = svg::dot(n, q[1] - a), f2 = svg::dot(n, q[2] - a),
                         f3 = svg::dot(n, q[3] - a);
            // Bernstein → power basis.
            const double A = -f0 + 3 * f1 - 3 * f2 + f3, B = 3 * f0 - 6 * f1 + 3 * f2, C = -3 * f0 + 3 * f1, D = f0;
            std::vector<double> r;
            roots01(A, B, C, D, r);
            const double l2 = svg::dot(b - a, b - a);
            for (double t : r) {
              const svg::Vec2 p = cubic_at(q, t);
              const double u = svg::dot(p - a, b - a) / l2;
              if (u >= -1e-9 && u <= 1 + 1e-9) ts.push_back(t);
            }
          }
      std::sort(ts.begin(), ts.end());
      // Keep parameters whose points are min_length apart from each other and from both ends.
      std::vector<double> keep;
      svg::Vec2 prev = q[0];
      for (double t : ts) {
        const svg::Vec2 p = cubic_at(q, t);
        if (svg::length(p - prev) < min_length || svg::length(p - q[3]) < min_length) continue;
        if (t <= 0 || t >= 1) continue;
        keep.push_back(t);
        prev = p;
      }
      svg::Vec2 cur[4] = {q[0], q[1], q[2], q[3]};
      double consumed = 0;
      for (double t : keep) {
        const double local = (t - consumed) / (1 - consumed);
        svg::Vec2 l[4], rr[4];
        split_cubic(cur, local, l, rr);
        nc.points.insert(nc.points.end(), {l[1], l[2], l[3]});
        std::copy(rr, rr + 4, cur);
        consumed = t;
      }
      nc.points.insert(nc.points.end(), {cur[1], cur[2], cur[3]});
    }
    out.push_back(std::move(nc));
  }
  return out;
}

}  // namespace aniclipart::rig
