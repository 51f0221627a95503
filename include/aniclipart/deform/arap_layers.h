// Layered rigs: one ARAP per layer mesh, each driven by its own subset of the global keypoints
// (AniClipart's layered mode; shared keypoints act as joints). Canvas pixels.
#pragma once

#include <ATen/core/Tensor.h>

#include <vector>

#include "aniclipart/deform/arap.h"

namespace aniclipart::deform {

/// Per-layer ARAP data and which global keypoints drive each layer's handles.
struct LayeredARAP {
  std::vector<ARAPData> layers;
  std::vector<at::Tensor> keypoint_indices;  ///< per layer: #K_l int64 rows of the global keypoints, in handle order
};

/// Precomputes every layer: meshes[l] = (vertices #V_l by 2, faces #F_l by 3), handle_vertices[l]
/// (#K_l mesh vertex indices) driven by keypoint_indices[l] (#K_l global keypoint indices).
/// Throws aniclipart::Error(Usage) naming the layer on mismatched sizes or a rejected mesh.
LayeredARAP arap_precompute_layers(const std::vector<at::Tensor>& vertices, const std::vector<at::Tensor>& faces,
                                   const std::vector<at::Tensor>& handle_vertices,
                                   const std::vector<at::Tensor>& keypoint_indices, double weight = 3000.0);

/// Solves every layer for the global keypoint targets (#Fr by #K by 2, canvas pixels): returns one
/// #Fr by #V_l by 2 float64 tensor per layer, differentiable w.r.t. `targets` (a keypoint shared by
/// several layers gets the sum of their gradients).
std::vector<at::Tensor> arap_solve_layers(const LayeredARAP& rig, const at::Tensor& targets);

}  // namespace aniclipart::deform
