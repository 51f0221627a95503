// Keypoint trajectories: one Bézier curve of order n per keypoint, optionally pinned to start at
// the keypoint, initialised by AniClipart's random walk of step `radius`. Canvas pixels.
#pragma once

#include <ATen/core/Tensor.h>

#include <cstdint>

namespace aniclipart::motion {

/// Trajectory parameters. `control_points` is the optimised leaf tensor.
struct BezierTrajectories {
  at::Tensor keypoints;       ///< #K by 2 rest keypoints (constant)
  at::Tensor control_points;  ///< #K by n+1 by 2 control points, requires_grad (a leaf)
  bool pin_start = true;      ///< the curve starts at the keypoint (official fix_start_points)
  int order() const { return static_cast<int>(control_points.size(1)) - 1; }
};

/// How to initialise trajectories (official defaults: cubic, radius 0.01 px, margin 5 px).
struct TrajectoryInit {
  int order = 3;          ///< Bézier order n >= 1
  double radius = 0.01;   ///< each control point = previous + radius · (U − 0.5, U − 0.5), U ~ U[0, 1)
  double margin = 5;      ///< all control points clipped to [margin, W − margin] × [margin, H − margin]; < 0: no clip
  bool pin_start = true;
  uint64_t seed = 1000;   ///< std::mt19937_64 seed (the official code uses Python's random: not bit-reproducible)
};

/// Random-walk initialisation (official init_bezier_with_start_point, any order): p0 = keypoint,
/// p_{i+1} = p_i + radius · (U − 0.5, U − 0.5), then clipped to the canvas margin.
///  keypoints: #K by 2 floating (canvas pixels); canvas_width/height > 0.
/// Returns trajectories whose control_points (#K by n+1 by 2, keypoints' dtype, requires_grad) are
/// a fresh leaf. Throws aniclipart::Error(Usage) on bad shapes, NaN keypoints or options.
BezierTrajectories init_trajectories(const at::Tensor& keypoints, double canvas_width, double canvas_height,
                                     const TrajectoryInit& init = {});

/// The control points actually used: with pin_start, row 0 of every curve is replaced by the
/// keypoint (so it gets no gradient), as the official MLP path does. #K by n+1 by 2.
at::Tensor effective_control_points(const BezierTrajectories& traj);

/// Keypoint positions at the times t (#F in [0, 1]): #F by #K by 2, differentiable w.r.t. the
/// control points.
at::Tensor sample_trajectories(const BezierTrajectories& traj, const at::Tensor& t);

/// In place, without autograd: resets row 0 of every curve to its keypoint (the official
/// non-MLP behaviour after each optimiser step when fix_start_points is set).
void reset_start_points_(BezierTrajectories& traj);

/// Per-frame mode (ablation: no trajectory parameterisation): each of the Q poses has its own free
/// offsets. positions[q] = keypoints + offsets[q]; with pin_first, pose 0 is the rest pose.
struct PerFramePoses {
  at::Tensor keypoints;  ///< #K by 2
  at::Tensor offsets;    ///< #Q by #K by 2, requires_grad (a leaf), pixels
  bool pin_first = true;
};

/// Zero offsets for `poses` (>= 1) poses (keypoints' dtype), requires_grad.
PerFramePoses init_per_frame(const at::Tensor& keypoints, int64_t poses, bool pin_first = true);

/// #Q by #K by 2 keypoint positions, differentiable w.r.t. offsets (pose 0's offsets get no
/// gradient when pinned).
at::Tensor per_frame_positions(const PerFramePoses& poses);

}  // namespace aniclipart::motion
