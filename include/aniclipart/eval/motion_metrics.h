// The paper's vector metrics of an animation (AniClipart §5.1): motion vibrancy, temporal
// consistency and geometric deviation. Canvas pixels; no model needed.
#pragma once

#include <ATen/core/Tensor.h>

#include <vector>

namespace aniclipart::eval {

/// Motion vibrancy from Bézier trajectories: the mean arc length of the K curves over t ∈ [0, 1].
///  control_points: #K by n+1 by 2 (n ≥ 1), canvas pixels. Arc length by adaptive Gauss–Legendre
///  quadrature of |B'(t)| (relative error < 1e-9 for cubics). Returns pixels.
double motion_vibrancy_bezier(const at::Tensor& control_points);

/// Motion vibrancy from per-frame keypoints (the paper's pseudo-trajectories, for trajectory-free
/// variants): the mean over keypoints of the summed lengths of the segments joining consecutive
/// frames. keypoints: #F by #K by 2 (F ≥ 1). Returns pixels.
double motion_vibrancy_polyline(const at::Tensor& keypoints);

/// Temporal consistency: the mean over consecutive frame pairs of the symmetric Hausdorff distance
/// between the frames' control-point sets. points: #F by #P by 2 (F ≥ 2, P ≥ 1). Returns pixels
/// (0 for a single frame). Exact (all pairs; O(F·P²)).
double temporal_consistency(const at::Tensor& points);

/// One subpath of the control-point array: points[first, first + count), closed or open.
struct PointRun {
  int64_t first = 0, count = 0;
  bool closed = false;
};

/// Discrete curvature at every control point of every run: κ = θ / (|v₋| + |v₊|), θ the angle
/// between v₋ = p_{i−1} → p_i and v₊ = p_i → p_{i+1} (radians), lengths in pixels. Closed runs wrap
/// around (a closing point equal to the first is dropped); the two end points of an open run, and
/// points whose neighbours coincide with them, get no curvature (NaN) and are left out of
/// geometric_deviation. points: #P by 2. Returns #P float64 (rad / px).
at::Tensor discrete_curvature(const at::Tensor& points, const std::vector<PointRun>& runs);

/// Geometric deviation: the mean over frames t ≥ 1 and control points i (those with a curvature in
/// frame 0) of |κ₀(i) − κ_t(i)|. points: #F by #P by 2 (F ≥ 2). Returns rad / px (0 for F = 1).
double geometric_deviation(const at::Tensor& points, const std::vector<PointRun>& runs);

/// All three, as reported by `aniclipart eval motion`.
struct MotionMetrics {
  double motion_vibrancy = 0;       ///< px (↑ more vivid)
  double temporal_consistency = 0;  ///< px (↓ smoother)
  double geometric_deviation = 0;   ///< rad/px (↓ less distortion)
  int64_t frames = 0, keypoints = 0, points = 0;
};

}  // namespace aniclipart::eval
