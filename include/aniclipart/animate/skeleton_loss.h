// The skeleton-fidelity loss (reference-implementation.md §9): bones should keep their rest
// lengths in every sampled pose. Canvas pixels; not normalised by rest length or pose count.
#pragma once

#include <ATen/core/Tensor.h>

#include <array>
#include <vector>

namespace aniclipart::animate {

/// L = Σ_q mean_b (‖k_q,i − k_q,j‖₂ − ℓ⁰_b)² over the Q poses and B bones b = (i, j), where ℓ⁰_b is
/// the bone's length in `rest` (#K by 2).
///  poses: #Q by #K by 2 floating (the Q unique sampled poses, canvas pixels), differentiable.
/// Returns a 0-d tensor of poses' dtype (px²); zero when there are no bones. The gradient of a
/// zero-length bone is taken as 0 (no NaN). Throws aniclipart::Error(Usage) on bad shapes or
/// bone indices outside [0, K).
at::Tensor skeleton_loss(const at::Tensor& poses, const at::Tensor& rest, const std::vector<std::array<int, 2>>& bones);

}  // namespace aniclipart::animate
