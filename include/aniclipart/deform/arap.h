// As-rigid-as-possible deformation of a 2-D triangle mesh by soft point handles: the edge-based
// two-step closed form of Igarashi & Igarashi (JGT 2009) that AniClipart uses (docs/deformation.md).
//
//   step 1 (similarity):  v'  = argmin Σ_edges |H_k v'_N(k)|²          + w² Σ_handles |v'_c − q_c|²
//   step 2 (rotation):    v'' = argmin Σ_edges |(v''_j − v''_i) − R_k e_k|² + w² Σ_handles |v''_c − q_c|²
//
// with R_k the rotation part (normalised similarity) of the per-edge fit of step 1. Both systems are
// built and factored once per mesh (arap_precompute, float64, CPU); every call of arap_solve is then a
// GEMM, a per-edge normalisation and one Cholesky solve, batched over frames, on the tensors' device
// (CPU or CUDA; LibTorch only). arap_solve is differentiable w.r.t. the targets (adjoint solves with
// the same factors). Coordinates are canvas pixels (x right, y down).
#pragma once

#include <ATen/core/Tensor.h>
#include <c10/core/Device.h>

namespace aniclipart::deform {

/// Everything arap_solve needs, precomputed for one mesh and one handle set. Float64 tensors unless
/// noted; all on one device.
struct ARAPData {
  at::Tensor rest;        ///< #V by 2, rest vertex positions
  at::Tensor faces;       ///< #F by 3, int64
  at::Tensor handles;     ///< #K, int64 mesh vertex index of each handle (target row order)
  double weight = 3000;   ///< soft handle weight w (residual weight; w² in the normal equations)
  at::Tensor edges;       ///< #E by 2, int64 (i < j), sorted lexicographically, unique
  at::Tensor neighbours;  ///< #E by 4, int64 (i, j, l, r); a missing r (boundary edge) is stored as i
  at::Tensor edge_fit;    ///< #E by 2 by 8: rows (c, s) of the similarity fit of the neighbourhood
                          ///< (interleaved x, y of neighbours i, j, l, r; zero for a missing r)
  at::Tensor edge_rest;   ///< #E by 2, rest edge vectors v_j − v_i
  at::Tensor step1;       ///< 2#V by 2#K: v' (interleaved) = step1 · q (interleaved)
  at::Tensor step2_chol;  ///< #V by #V lower Cholesky factor of A2ᵀA2 (Laplacian + w² at handles)
  int64_t num_vertices() const { return rest.size(0); }
  int64_t num_handles() const { return handles.size(0); }
  int64_t num_edges() const { return edges.size(0); }
};

/// Precomputes the two-step ARAP for a mesh.
///  vertices: #V by 2 rest positions (any floating dtype, CPU or not; copied to float64 CPU),
///  faces: #F by 3 integer vertex indices, every vertex used by some face,
///  handles: #K distinct integer vertex indices (the keypoints), at least 2 in every connected
///  component of the mesh; weight > 0 (AniClipart: 3000).
/// Throws aniclipart::Error(Usage) naming the argument on bad shapes, indices, NaNs, unused vertices
/// or under-constrained components. Cost: O(E·V²) once (dense QR of the step-1 system).
ARAPData arap_precompute(const at::Tensor& vertices, const at::Tensor& faces, const at::Tensor& handles,
                         double weight = 3000.0);

/// Moves every tensor of `data` to `device` (e.g. CUDA for the per-frame solves).
ARAPData arap_data_to(const ARAPData& data, c10::Device device);

/// Deforms the mesh for a batch of frames.
///  targets: #Fr by #K by 2 handle targets (canvas pixels), rows in `data.handles` order, on
///  data's device, any floating dtype (computed in float64).
/// Returns #Fr by #V by 2 float64 deformed vertices (step two). Differentiable w.r.t. `targets`
/// (a torch::autograd::Function whose backward reuses the factorisation). An edge whose fitted
/// similarity vanishes (|(c, s)| < 1e-12) keeps a zero-guarded direction instead of producing NaN.
at::Tensor arap_solve(const ARAPData& data, const at::Tensor& targets);

/// Step one only (the similarity solve), #Fr by #V by 2 float64, differentiable (plain tensor ops).
/// For inspection and reference tests; arap_solve does not call it.
at::Tensor arap_similarity_step(const ARAPData& data, const at::Tensor& targets);

}  // namespace aniclipart::deform
