// deform_systems: the ARAP and harmonic-weight systems assembled on plain arrays.
#include "deform_systems.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "aniclipart/core/error.h"

namespace aniclipart::deform {
namespace {

// Solves the 4×4 system M X = B (B is 4 by n, row-major) by Gaussian elimination with partial
// pivoting. Returns false if M is singular to working precision.
bool solve4(std::array<double, 16> m, std::vector<double>& b, int n) {
  for (int col = 0; col < 4; ++col) {
    int piv = col;
    for (int r = col + 1; r < 4; ++r)
      if (std::abs(m[r * 4 + col]) > std::abs(m[piv * 4 + col])) piv = r;
    if (std::abs(m[piv * 4 + col]) < 1e-300) return false;
    if (piv != col) {
      for (int c = 0; c < 4; ++c) std::swap(m[col * 4 + c], m[piv * 4 + c]);
      for (int c = 0; c < n; ++c) std::swap(b[col * n + c], b[piv * n + c]);
    }
    for (int r = 0; r < 4; ++r) {
      if (r == col) continue;
      const double f = m[r * 4 + col] / m[col * 4 + col];
      if (f == 0) continue;
      for (int c = 0; c < 4; ++c) m[r * 4 + c] -= f * m[col * 4 + c];
      for (int c = 0; c < n; ++c) b[r * n + c] -= f * b[col * n + c];
    }
  }
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < n; ++c) b[r * n + c] /= m[r * 4 + r];
  return true;
}

// The (c, s) rows of the least-squares similarity fit (c, s, tx, ty) = (GᵀG)⁻¹Gᵀ v'_N, with G's rows
// [x, y, 1, 0] and [y, −x, 0, 1] per neighbour. Coordinates are taken relative to the first
// neighbour (this leaves c and s unchanged and keeps GᵀG well conditioned). `out` is 2 by 8.
bool similarity_fit(const std::vector<std::array<double, 2>>& pts, double* out) {
  const int n = static_cast<int>(pts.size());
  const double ox = pts[0][0], oy = pts[0][1];
  std::vector<double> g(static_cast<size_t>(2 * n) * 4, 0.0);  // 2n by 4
  for (int a = 0; a < n; ++a) {
    const double x = pts[a][0] - ox, y = pts[a][1] - oy;
    double* r0 = &g[(2 * a) * 4];
    double* r1 = &g[(2 * a + 1) * 4];
    r0[0] = x, r0[1] = y, r0[2] = 1, r0[3] = 0;
    r1[0] = y, r1[1] = -x, r1[2] = 0, r1[3] = 1;
  }
  std::array<double, 16> gtg{};
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) {
      double s = 0;
      for (int k = 0; k < 2 * n; ++k) s += g[k * 4 + r] * g[k * 4 + c];
      gtg[r * 4 + c] = s;
    }
  std::vector<double> gt(static_cast<size_t>(4) * 2 * n);  // 4 by 2n
  for (int r = 0; r < 4; ++r)
    for (int k = 0; k < 2 * n; ++k) gt[r * 2 * n + k] = g[k * 4 + r];
  if (!solve4(gtg, gt, 2 * n)) return false;
  std::fill(out, out + 16, 0.0);
  for (int r = 0; r < 2; ++r)
    for (int k = 0; k < 2 * n; ++k) out[r * 8 + k] = gt[r * 2 * n + k];
  return true;
}

void check_finite(const double* rest, int64_t nv) {
  for (int64_t k = 0; k < 2 * nv; ++k) ANICLIPART_CHECK(std::isfinite(rest[k]), "vertices contain NaN or infinity");
}

}  // namespace

ArapSystem arap_system(const double* p, int64_t nv, const int64_t* faces, int64_t nf, const int64_t* h, int64_t nk,
                       double weight) {
  ANICLIPART_CHECK(nv >= 3, "vertices must have shape [>=3, 2], got [", nv, ", 2]");
  ANICLIPART_CHECK(nf >= 1, "faces must have shape [>0, 3]");
  ANICLIPART_CHECK(nk >= 2, "handles must have shape [>=2]");
  ANICLIPART_CHECK(std::isfinite(weight) && weight > 0, "weight must be positive, got ", weight);
  check_finite(p, nv);
  ArapSystem s;
  s.num_vertices = nv, s.num_handles = nk, s.weight = weight;
  s.topo = mesh_topology(faces, nf, nv);  // checks face indices, unused vertices
  const MeshTopology& topo = s.topo;
  std::vector<char> seen(nv, 0);
  for (int64_t c = 0; c < nk; ++c) {
    ANICLIPART_CHECK(h[c] >= 0 && h[c] < nv, "handle ", c, " = ", h[c], " is not a vertex index in [0, ", nv, ")");
    ANICLIPART_CHECK(!seen[h[c]], "handle vertex ", h[c], " appears twice");
    seen[h[c]] = 1;
  }
  std::vector<int> handles_in(topo.num_components, 0);
  for (int64_t c = 0; c < nk; ++c) ++handles_in[topo.component[h[c]]];
  for (int comp = 0; comp < topo.num_components; ++comp)
    ANICLIPART_CHECK(handles_in[comp] >= 2, "mesh component ", comp, " has ", handles_in[comp],
                     " handle(s); ARAP needs at least 2 per connected component");

  const int64_t ne = static_cast<int64_t>(topo.edges.size());
  s.edges.resize(2 * ne), s.neighbours.resize(4 * ne), s.edge_fit.assign(16 * ne, 0.0), s.edge_rest.resize(2 * ne);
  s.step1.reserve(static_cast<size_t>(16 * ne + 2 * nk));
  for (int64_t k = 0; k < ne; ++k) {
    const auto& e = topo.edges[k];
    const int64_t i = e.i, j = e.j;
    s.edges[2 * k] = i, s.edges[2 * k + 1] = j;
    std::vector<int64_t> nb{i, j};
    if (e.l >= 0) nb.push_back(e.l);
    if (e.r >= 0) nb.push_back(e.r);
    for (int a = 0; a < 4; ++a) s.neighbours[4 * k + a] = a < static_cast<int>(nb.size()) ? nb[a] : i;
    std::vector<std::array<double, 2>> pts;
    for (int64_t v : nb) pts.push_back({p[2 * v], p[2 * v + 1]});
    double* g = s.edge_fit.data() + k * 16;
    ANICLIPART_CHECK(similarity_fit(pts, g), "edge (", i, ", ", j, ") has a degenerate neighbourhood");
    const double ex = p[2 * j] - p[2 * i], ey = p[2 * j + 1] - p[2 * i + 1];
    s.edge_rest[2 * k] = ex, s.edge_rest[2 * k + 1] = ey;
    // H_k = O − E_k · g, with O picking v'_j − v'_i and E_k = [[ex, ey], [ey, −ex]].
    double hk[2][8] = {};
    hk[0][0] = -1, hk[0][2] = 1, hk[1][1] = -1, hk[1][3] = 1;
    for (int c = 0; c < 8; ++c) {
      hk[0][c] -= ex * g[c] + ey * g[8 + c];
      hk[1][c] -= ey * g[c] - ex * g[8 + c];
    }
    for (size_t a = 0; a < nb.size(); ++a)
      for (int r = 0; r < 2; ++r)
        for (int xy = 0; xy < 2; ++xy) s.step1.push_back({2 * k + r, 2 * nb[a] + xy, hk[r][2 * a + xy]});
  }
  for (int64_t c = 0; c < nk; ++c)
    for (int xy = 0; xy < 2; ++xy) s.step1.push_back({2 * ne + 2 * c + xy, 2 * h[c] + xy, weight});
  s.step2.reserve(4 * ne + nk);
  for (const auto& e : topo.edges) {
    s.step2.push_back({e.i, e.i, 1.0}), s.step2.push_back({e.j, e.j, 1.0});
    s.step2.push_back({e.i, e.j, -1.0}), s.step2.push_back({e.j, e.i, -1.0});
  }
  for (int64_t c = 0; c < nk; ++c) s.step2.push_back({h[c], h[c], weight * weight});
  return s;
}

HarmonicSystem harmonic_system(const double* p, int64_t nv, const int64_t* fp, int64_t nf, const int64_t* h,
                               int64_t nk) {
  ANICLIPART_CHECK(nv >= 3, "vertices must be a floating tensor of shape [>=3, 2]");
  ANICLIPART_CHECK(nf >= 1, "faces must be an integer tensor of shape [>0, 3]");
  ANICLIPART_CHECK(nk >= 1, "handles must be an integer tensor of shape [>=1]");
  check_finite(p, nv);
  const MeshTopology topo = mesh_topology(fp, nf, nv);
  HarmonicSystem s;
  s.num_vertices = nv, s.num_handles = nk;
  s.handle_of_vertex.assign(nv, -1);
  std::vector<int> comp_handles(topo.num_components, 0);
  for (int64_t c = 0; c < nk; ++c) {
    ANICLIPART_CHECK(h[c] >= 0 && h[c] < nv, "handle ", c, " = ", h[c], " is not a vertex index");
    ANICLIPART_CHECK(s.handle_of_vertex[h[c]] < 0, "handle vertex ", h[c], " appears twice");
    s.handle_of_vertex[h[c]] = c;
    ++comp_handles[topo.component[h[c]]];
  }
  for (int comp = 0; comp < topo.num_components; ++comp)
    ANICLIPART_CHECK(comp_handles[comp] >= 1, "mesh component ", comp, " has no handle");
  // Cotangent Laplacian (positive semi-definite form: L_ii = Σ w_ij, L_ij = −w_ij).
  std::vector<double> w_edge(topo.edges.size(), 0.0);
  auto edge_index = [&](int64_t a, int64_t b) {
    if (a > b) std::swap(a, b);
    size_t lo = 0, hi = topo.edges.size();
    while (lo < hi) {
      const size_t mid = (lo + hi) / 2;
      const auto& e = topo.edges[mid];
      if (e.i < a || (e.i == a && e.j < b)) lo = mid + 1;
      else hi = mid;
    }
    return lo;
  };
  for (int64_t t = 0; t < nf; ++t)
    for (int k = 0; k < 3; ++k) {
      const int64_t o = fp[3 * t + k], a = fp[3 * t + (k + 1) % 3], b = fp[3 * t + (k + 2) % 3];
      const double ux = p[2 * a] - p[2 * o], uy = p[2 * a + 1] - p[2 * o + 1];
      const double vx = p[2 * b] - p[2 * o], vy = p[2 * b + 1] - p[2 * o + 1];
      const double cr = std::abs(ux * vy - uy * vx);
      ANICLIPART_CHECK(cr > 0, "face ", t, " is degenerate (zero area)");
      w_edge[edge_index(a, b)] += 0.5 * (ux * vx + uy * vy) / cr;  // ½ cot of the angle at o
    }
  double mean = 0;
  for (double w : w_edge) mean += std::abs(w);
  mean /= static_cast<double>(w_edge.size());
  s.laplacian.reserve(4 * topo.edges.size());
  for (size_t k = 0; k < topo.edges.size(); ++k) {
    const double w = std::max(w_edge[k], 1e-8 * mean);
    const int64_t i = topo.edges[k].i, j = topo.edges[k].j;
    s.laplacian.push_back({i, i, w}), s.laplacian.push_back({j, j, w});
    s.laplacian.push_back({i, j, -w}), s.laplacian.push_back({j, i, -w});
  }
  return s;
}

}  // namespace aniclipart::deform
