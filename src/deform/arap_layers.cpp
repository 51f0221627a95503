// Layered ARAP: one precompute and one solve per layer.
#include "aniclipart/deform/arap_layers.h"

#include <ATen/ATen.h>

#include "aniclipart/core/error.h"

namespace aniclipart::deform {

LayeredARAP arap_precompute_layers(const std::vector<at::Tensor>& vertices, const std::vector<at::Tensor>& faces,
                                   const std::vector<at::Tensor>& handle_vertices,
                                   const std::vector<at::Tensor>& keypoint_indices, double weight) {
  const size_t n = vertices.size();
  ANICLIPART_CHECK(n >= 1 && faces.size() == n && handle_vertices.size() == n && keypoint_indices.size() == n,
                   "need the same number (>= 1) of vertex, face, handle and keypoint-index tensors, got ", n, ", ",
                   faces.size(), ", ", handle_vertices.size(), ", ", keypoint_indices.size());
  LayeredARAP rig;
  for (size_t l = 0; l < n; ++l) {
    const at::Tensor& kp = keypoint_indices[l];
    ANICLIPART_CHECK(kp.defined() && kp.dim() == 1 && !at::isFloatingType(kp.scalar_type()) &&
                         handle_vertices[l].defined() && kp.size(0) == handle_vertices[l].numel(),
                     "layer ", l, ": keypoint_indices must be an integer tensor with one entry per handle vertex");
    try {
      rig.layers.push_back(arap_precompute(vertices[l], faces[l], handle_vertices[l], weight));
    } catch (const Error& e) {
      throw Error(e.kind(), str_cat("layer ", l, ": ", e.what()));
    }
    rig.keypoint_indices.push_back(kp.to(at::kCPU, at::kLong).contiguous());
  }
  return rig;
}

std::vector<at::Tensor> arap_solve_layers(const LayeredARAP& rig, const at::Tensor& targets) {
  ANICLIPART_CHECK(rig.layers.size() == rig.keypoint_indices.size() && !rig.layers.empty(), "rig has no layers");
  ANICLIPART_CHECK(targets.defined() && targets.dim() == 3 && targets.size(2) == 2,
                   "targets must have shape [Fr, K, 2]");
  std::vector<at::Tensor> out;
  for (size_t l = 0; l < rig.layers.size(); ++l) {
    const at::Tensor& kp = rig.keypoint_indices[l];
    ANICLIPART_CHECK(kp.numel() == 0 || (kp.min().item<int64_t>() >= 0 && kp.max().item<int64_t>() < targets.size(1)),
                     "layer ", l, ": keypoint index out of range for ", targets.size(1), " keypoints");
    out.push_back(arap_solve(rig.layers[l], targets.index_select(1, kp.to(targets.device()))));
  }
  return out;
}

}  // namespace aniclipart::deform
