// Deformer: a rig's layer meshes precomputed once (ARAP or the LBS baseline), then, per batch of
// poses, keypoint targets → deformed layer meshes → the bound scene's path points. Differentiable
// end to end w.r.t. the keypoints (the optimisation loop drives it). Canvas pixels, float64.
#pragma once

#include <ATen/core/Tensor.h>
#include <c10/core/Device.h>

#include <string>
#include <vector>

#include "aniclipart/anim/animation.h"
#include "aniclipart/anim/rigged.h"
#include "aniclipart/deform/arap.h"
#include "aniclipart/deform/lbs.h"
#include "aniclipart/deform/warp.h"

namespace aniclipart::anim {

struct Deformer {
  DeformMethod method = DeformMethod::Arap;
  double handle_weight = 3000;
  std::vector<deform::ARAPData> arap;       ///< per layer (method Arap)
  std::vector<deform::LBSData> lbs;         ///< per layer (method Lbs)
  std::vector<at::Tensor> keypoint_indices; ///< per layer: #K_l int64 global keypoint of each handle
  std::vector<at::Tensor> faces;            ///< per layer: #F_l by 3 int64
  deform::PointBinding binding;             ///< one row per bound point, rig (contour) order
  at::Tensor scene_order;                   ///< #P int64: rig-order index of each scene-order point
  int64_t num_keypoints = 0;
};

/// Precomputes every layer of `rigged.rig` (DeformMethod::None is refused: it has no mesh to solve).
/// Throws input_error(file, …) naming the layer when a layer's mesh or handles are rejected.
Deformer make_deformer(const RiggedClipart& rigged, DeformMethod method, double handle_weight = 3000,
                       const std::string& file = "");

/// Moves the deformer's tensors to `device`.
Deformer deformer_to(const Deformer& d, c10::Device device);

/// Deformed vertices of every layer: keypoints #Q by #K by 2 (any floating dtype, the deformer's
/// device) → per layer #Q by #V_l by 2 float64. Differentiable w.r.t. keypoints.
std::vector<at::Tensor> deform_layers(const Deformer& d, const at::Tensor& keypoints);

/// The bound scene's path points (scene order) for the given layer vertices: #Q by #P by 2 float64.
at::Tensor layer_vertices_to_scene_points(const Deformer& d, const std::vector<at::Tensor>& layer_vertices);

/// deform_layers then layer_vertices_to_scene_points: #Q by #K by 2 → #Q by #P by 2 float64.
at::Tensor deform_scene_points(const Deformer& d, const at::Tensor& keypoints);

/// The rig's rest keypoints as #K by 2 float64 (CPU).
at::Tensor rest_keypoints(const rig::Rig& rig);

/// The bound scene's rest points as #P by 2 float64 (CPU), scene order.
at::Tensor rest_scene_points(const RiggedClipart& rigged);

}  // namespace aniclipart::anim
