// lbs_precompute (harmonic weights, clamped cotangent Laplacian) and lbs_solve.
#include "aniclipart/deform/lbs.h"

#include <ATen/ATen.h>

#include <cmath>
#include <vector>

#include "aniclipart/core/error.h"
#include "mesh_topology.h"

namespace aniclipart::deform {

LBSData lbs_precompute(const at::Tensor& vertices, const at::Tensor& faces, const at::Tensor& handles) {
  ANICLIPART_CHECK(vertices.defined() && vertices.dim() == 2 && vertices.size(1) == 2 && vertices.size(0) >= 3 &&
                       at::isFloatingType(vertices.scalar_type()),
                   "vertices must be a floating tensor of shape [>=3, 2]");
  ANICLIPART_CHECK(faces.defined() && faces.dim() == 2 && faces.size(1) == 3 && faces.size(0) >= 1 &&
                       !at::isFloatingType(faces.scalar_type()),
                   "faces must be an integer tensor of shape [>0, 3]");
  ANICLIPART_CHECK(handles.defined() && handles.dim() == 1 && handles.size(0) >= 1 &&
                       !at::isFloatingType(handles.scalar_type()),
                   "handles must be an integer tensor of shape [>=1]");
  LBSData d;
  d.rest = vertices.detach().to(at::kCPU, at::kDouble).contiguous().clone();
  d.handles = handles.detach().to(at::kCPU, at::kLong).contiguous().clone();
  ANICLIPART_CHECK(d.rest.isfinite().all().item<bool>(), "vertices contain NaN or infinity");
  const at::Tensor f = faces.detach().to(at::kCPU, at::kLong).contiguous();
  const int64_t nv = d.rest.size(0), nk = d.handles.size(0), nf = f.size(0);
  const MeshTopology topo = mesh_topology(f, nv);
  const auto* h = d.handles.data_ptr<int64_t>();
  std::vector<int> is_handle(nv, -1), comp_handles(topo.num_components, 0);
  for (int64_t c = 0; c < nk; ++c) {
    ANICLIPART_CHECK(h[c] >= 0 && h[c] < nv, "handle ", c, " = ", h[c], " is not a vertex index");
    ANICLIPART_CHECK(is_handle[h[c]] < 0, "handle vertex ", h[c], " appears twice");
    is_handle[h[c]] = static_cast<int>(c);
    ++comp_handles[topo.component[h[c]]];
  }
  for (int comp = 0; comp < topo.num_components; ++comp)
    ANICLIPART_CHECK(comp_handles[comp] >= 1, "mesh component ", comp, " has no handle");

  // Cotangent Laplacian (positive semi-definite form: L_ii = Σ w_ij, L_ij = −w_ij).
  const auto* p = d.rest.data_ptr<double>();
  const auto* fp = f.data_ptr<int64_t>();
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
  at::Tensor lap = at::zeros({nv, nv}, at::kDouble);
  auto* lp = lap.data_ptr<double>();
  for (size_t k = 0; k < topo.edges.size(); ++k) {
    const double w = std::max(w_edge[k], 1e-8 * mean);
    const int64_t i = topo.edges[k].i, j = topo.edges[k].j;
    lp[i * nv + i] += w, lp[j * nv + j] += w, lp[i * nv + j] -= w, lp[j * nv + i] -= w;
  }
  // Dirichlet at the handles: L_ff W_f = −L_fh I.
  std::vector<int64_t> free_idx;
  for (int64_t v = 0; v < nv; ++v)
    if (is_handle[v] < 0) free_idx.push_back(v);
  d.weights = at::zeros({nv, nk}, at::kDouble);
  for (int64_t c = 0; c < nk; ++c) d.weights[h[c]][c] = 1.0;
  if (!free_idx.empty()) {
    at::Tensor fi = at::tensor(free_idx, at::kLong);
    at::Tensor lff = lap.index_select(0, fi).index_select(1, fi);
    at::Tensor lfh = lap.index_select(0, fi).index_select(1, d.handles);
    at::Tensor wf = at::linalg_solve(lff, -lfh);
    d.weights.index_copy_(0, fi, wf);
  }
  return d;
}

LBSData lbs_data_to(const LBSData& data, c10::Device device) {
  return {data.rest.to(device), data.handles.to(device), data.weights.to(device)};
}

at::Tensor lbs_solve(const LBSData& data, const at::Tensor& targets) {
  ANICLIPART_CHECK(data.weights.defined(), "data is empty: call lbs_precompute first");
  const int64_t nk = data.handles.size(0);
  ANICLIPART_CHECK(targets.defined() && targets.dim() == 3 && targets.size(1) == nk && targets.size(2) == 2 &&
                       at::isFloatingType(targets.scalar_type()),
                   "targets must be a floating tensor of shape [Fr, ", nk, ", 2]");
  ANICLIPART_CHECK(targets.device() == data.weights.device(), "targets and LBS data are on different devices");
  at::Tensor shift = targets.to(at::kDouble) - data.rest.index_select(0, data.handles).unsqueeze(0);  // [Fr, K, 2]
  return data.rest.unsqueeze(0) + at::matmul(data.weights.unsqueeze(0), shift);
}

}  // namespace aniclipart::deform
