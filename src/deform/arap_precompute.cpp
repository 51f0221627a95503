// arap_precompute: edges, per-edge neighbourhoods and similarity fits, the step-1 map (dense QR of
// the stacked system, once) and the step-2 Cholesky factor. See docs/deformation.md.
#include <ATen/ATen.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numeric>
#include <vector>

#include "aniclipart/core/error.h"
#include "aniclipart/deform/arap.h"
#include "mesh_topology.h"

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

}  // namespace

ARAPData arap_precompute(const at::Tensor& vertices, const at::Tensor& faces, const at::Tensor& handles,
                         double weight) {
  ANICLIPART_CHECK(vertices.defined() && vertices.dim() == 2 && vertices.size(1) == 2 && vertices.size(0) >= 3,
                   "vertices must have shape [>=3, 2], got ", vertices.defined() ? vertices.sizes() : at::IntArrayRef{});
  ANICLIPART_CHECK(at::isFloatingType(vertices.scalar_type()), "vertices must be a floating tensor");
  ANICLIPART_CHECK(faces.defined() && faces.dim() == 2 && faces.size(1) == 3 && faces.size(0) >= 1,
                   "faces must have shape [>0, 3]");
  ANICLIPART_CHECK(!at::isFloatingType(faces.scalar_type()), "faces must be an integer tensor");
  ANICLIPART_CHECK(handles.defined() && handles.dim() == 1 && handles.size(0) >= 2,
                   "handles must have shape [>=2]");
  ANICLIPART_CHECK(!at::isFloatingType(handles.scalar_type()), "handles must be an integer tensor");
  ANICLIPART_CHECK(std::isfinite(weight) && weight > 0, "weight must be positive, got ", weight);

  ARAPData d;
  d.weight = weight;
  d.rest = vertices.detach().to(at::kCPU, at::kDouble).contiguous().clone();
  d.faces = faces.detach().to(at::kCPU, at::kLong).contiguous().clone();
  d.handles = handles.detach().to(at::kCPU, at::kLong).contiguous().clone();
  ANICLIPART_CHECK(d.rest.isfinite().all().item<bool>(), "vertices contain NaN or infinity");
  const int64_t nv = d.rest.size(0), nk = d.handles.size(0);

  const MeshTopology topo = mesh_topology(d.faces, nv);  // checks face indices, unused vertices
  const auto* h = d.handles.data_ptr<int64_t>();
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
  const auto* p = d.rest.data_ptr<double>();
  d.edges = at::empty({ne, 2}, at::kLong);
  d.neighbours = at::empty({ne, 4}, at::kLong);
  d.edge_fit = at::zeros({ne, 2, 8}, at::kDouble);
  d.edge_rest = at::empty({ne, 2}, at::kDouble);
  auto* pe = d.edges.data_ptr<int64_t>();
  auto* pn = d.neighbours.data_ptr<int64_t>();
  auto* pg = d.edge_fit.data_ptr<double>();
  auto* pr = d.edge_rest.data_ptr<double>();
  // Dense step-1 system A1 [(2E + 2K), 2V], unknowns interleaved (x0, y0, x1, y1, ...).
  at::Tensor a1 = at::zeros({2 * ne + 2 * nk, 2 * nv}, at::kDouble);
  auto* pa = a1.data_ptr<double>();
  const int64_t cols = 2 * nv;
  for (int64_t k = 0; k < ne; ++k) {
    const auto& e = topo.edges[k];
    const int64_t i = e.i, j = e.j;
    pe[2 * k] = i, pe[2 * k + 1] = j;
    std::vector<int64_t> nb{i, j};
    if (e.l >= 0) nb.push_back(e.l);
    if (e.r >= 0) nb.push_back(e.r);
    for (int a = 0; a < 4; ++a) pn[4 * k + a] = a < static_cast<int>(nb.size()) ? nb[a] : i;
    std::vector<std::array<double, 2>> pts;
    for (int64_t v : nb) pts.push_back({p[2 * v], p[2 * v + 1]});
    double* g = pg + k * 16;
    ANICLIPART_CHECK(similarity_fit(pts, g), "edge (", i, ", ", j, ") has a degenerate neighbourhood");
    const double ex = p[2 * j] - p[2 * i], ey = p[2 * j + 1] - p[2 * i + 1];
    pr[2 * k] = ex, pr[2 * k + 1] = ey;
    // H_k = O − E_k · g, with O picking v'_j − v'_i and E_k = [[ex, ey], [ey, −ex]].
    double hk[2][8] = {};
    hk[0][0] = -1, hk[0][2] = 1, hk[1][1] = -1, hk[1][3] = 1;
    for (int c = 0; c < 8; ++c) {
      hk[0][c] -= ex * g[c] + ey * g[8 + c];
      hk[1][c] -= ey * g[c] - ex * g[8 + c];
    }
    for (size_t a = 0; a < nb.size(); ++a)
      for (int r = 0; r < 2; ++r)
        for (int xy = 0; xy < 2; ++xy) pa[(2 * k + r) * cols + 2 * nb[a] + xy] += hk[r][2 * a + xy];
  }
  at::Tensor rhs1 = at::zeros({2 * ne + 2 * nk, 2 * nk}, at::kDouble);
  auto* pb = rhs1.data_ptr<double>();
  for (int64_t c = 0; c < nk; ++c)
    for (int xy = 0; xy < 2; ++xy) {
      pa[(2 * ne + 2 * c + xy) * cols + 2 * h[c] + xy] = weight;
      pb[(2 * ne + 2 * c + xy) * (2 * nk) + 2 * c + xy] = weight;
    }
  // step1 = A1⁺ [0; w I]: least squares by QR with column pivoting (no normal equations).
  auto [sol, residuals, rank, sv] = at::linalg_lstsq(a1, rhs1, c10::nullopt, std::string("gelsy"));
  ANICLIPART_CHECK(rank.item<int64_t>() == 2 * nv, "the step-1 system is rank deficient (rank ",
                   rank.item<int64_t>(), " of ", 2 * nv, "): degenerate mesh geometry");
  d.step1 = sol.contiguous();

  // Step 2: A2ᵀA2 = graph Laplacian of the edges + w² at the handle diagonal; shared by x and y.
  at::Tensor n2 = at::zeros({nv, nv}, at::kDouble);
  auto* pl = n2.data_ptr<double>();
  for (const auto& e : topo.edges) {
    pl[e.i * nv + e.i] += 1, pl[e.j * nv + e.j] += 1;
    pl[e.i * nv + e.j] -= 1, pl[e.j * nv + e.i] -= 1;
  }
  for (int64_t c = 0; c < nk; ++c) pl[h[c] * nv + h[c]] += weight * weight;
  auto [chol, info] = at::linalg_cholesky_ex(n2);
  ANICLIPART_CHECK(info.item<int64_t>() == 0, "the step-2 system is not positive definite");
  d.step2_chol = chol.contiguous();
  return d;
}

ARAPData arap_data_to(const ARAPData& data, c10::Device device) {
  ARAPData d = data;
  for (at::Tensor* t : {&d.rest, &d.faces, &d.handles, &d.edges, &d.neighbours, &d.edge_fit, &d.edge_rest,
                        &d.step1, &d.step2_chol})
    *t = t->to(device);
  return d;
}

}  // namespace aniclipart::deform
