// lbs_precompute (harmonic weights, clamped cotangent Laplacian) and lbs_solve.
#include "aniclipart/deform/lbs.h"

#include <ATen/ATen.h>

#include <vector>

#include "aniclipart/core/error.h"
#include "deform_systems.h"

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
  const at::Tensor f = faces.detach().to(at::kCPU, at::kLong).contiguous();
  const int64_t nv = d.rest.size(0), nk = d.handles.size(0);
  const auto* h = d.handles.data_ptr<int64_t>();
  const HarmonicSystem sys =
      harmonic_system(d.rest.data_ptr<double>(), nv, f.data_ptr<int64_t>(), f.size(0), h, nk);
  at::Tensor lap = at::zeros({nv, nv}, at::kDouble);
  auto* lp = lap.data_ptr<double>();
  for (const MatrixEntry& e : sys.laplacian) lp[e.row * nv + e.col] += e.value;
  // Dirichlet at the handles: L_ff W_f = −L_fh I.
  std::vector<int64_t> free_idx;
  for (int64_t v = 0; v < nv; ++v)
    if (sys.handle_of_vertex[v] < 0) free_idx.push_back(v);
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
