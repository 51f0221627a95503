// Bézier curves of any order as tensors: Bernstein basis matrices and batched sampling.
// Points are canvas pixels (x right, y down); everything is differentiable (plain tensor ops).
#pragma once

#include <ATen/core/Tensor.h>

namespace aniclipart::motion {

/// Bernstein basis of order n >= 1 at the times t: B[f, i] = C(n, i) t_f^i (1 − t_f)^(n − i).
///  t: #F floating tensor (values in [0, 1]); returns #F by n+1 in t's dtype and device.
/// Throws aniclipart::Error(Usage) if n < 1 or t is not a 1-D floating tensor.
at::Tensor bernstein_matrix(const at::Tensor& t, int order);

/// Samples one curve per keypoint: positions[f, k] = Σ_i B[f, i] · control[k, i].
///  control: #K by n+1 by 2 control points (n >= 1), t: #F sample times in [0, 1].
/// Returns #F by #K by 2 in control's dtype; gradients reach `control` (and `t`).
at::Tensor sample_bezier(const at::Tensor& control, const at::Tensor& t);

}  // namespace aniclipart::motion
