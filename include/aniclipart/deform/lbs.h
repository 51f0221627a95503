// Linear blend skinning with point handles: the ablation baseline for ARAP (docs/deformation.md).
// Weights are harmonic (one linear solve): the cotangent Laplacian, with negative cotangent
// weights clamped, so weights lie in [0, 1] and sum to one. Canvas pixels.
#pragma once

#include <ATen/core/Tensor.h>
#include <c10/core/Device.h>

namespace aniclipart::deform {

/// Precomputed skinning weights for one mesh and handle set (float64, one device).
struct LBSData {
  at::Tensor rest;     ///< #V by 2 rest positions
  at::Tensor handles;  ///< #K int64 handle vertex indices
  at::Tensor weights;  ///< #V by #K, rows sum to 1, weights[handles[k], j] = δ_kj
};

/// Harmonic weights: for each handle k, w_k minimises the cotangent Dirichlet energy w_kᵀ L w_k with
/// w_k = δ_kj at handle j (natural boundary elsewhere). Edge weights ½(cot α + cot β) are clamped
/// to >= 1e-8 · mean, which makes L an M-matrix (maximum principle: 0 <= w <= 1, exact partition
/// of unity up to rounding) and keeps the mesh connected.
///  vertices: #V by 2, faces: #F by 3 integer (every vertex used), handles: #K >= 1 distinct,
///  at least one per connected component. Throws aniclipart::Error(Usage) on bad input.
LBSData lbs_precompute(const at::Tensor& vertices, const at::Tensor& faces, const at::Tensor& handles);

/// Moves every tensor of `data` to `device`.
LBSData lbs_data_to(const LBSData& data, c10::Device device);

/// Point-handle LBS: v[f] = rest + weights · (targets[f] − rest[handles]) (handles carry only
/// translations). targets: #Fr by #K by 2 floating on data's device. Returns #Fr by #V by 2
/// float64, differentiable w.r.t. targets.
at::Tensor lbs_solve(const LBSData& data, const at::Tensor& targets);

}  // namespace aniclipart::deform
