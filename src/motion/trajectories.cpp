// Bézier trajectory initialisation, pinning and sampling; the per-frame ablation mode.
#include "aniclipart/motion/trajectories.h"

#include <ATen/ATen.h>
#include <ATen/core/grad_mode.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "aniclipart/core/error.h"
#include "aniclipart/motion/bezier.h"

namespace aniclipart::motion {
namespace {

void check_keypoints(const at::Tensor& kp) {
  ANICLIPART_CHECK(kp.defined() && kp.dim() == 2 && kp.size(1) == 2 && kp.size(0) >= 1,
                   "keypoints must have shape [>0, 2], got ", kp.defined() ? kp.sizes() : at::IntArrayRef{});
  ANICLIPART_CHECK(at::isFloatingType(kp.scalar_type()), "keypoints must be a floating tensor");
  ANICLIPART_CHECK(kp.isfinite().all().item<bool>(), "keypoints contain NaN or infinity");
}

}  // namespace

BezierTrajectories init_trajectories(const at::Tensor& keypoints, double canvas_width, double canvas_height,
                                     const TrajectoryInit& init) {
  check_keypoints(keypoints);
  ANICLIPART_CHECK(init.order >= 1, "order must be >= 1, got ", init.order);
  ANICLIPART_CHECK(std::isfinite(init.radius) && init.radius >= 0, "radius must be >= 0, got ", init.radius);
  ANICLIPART_CHECK(canvas_width > 0 && canvas_height > 0, "canvas size must be positive");
  ANICLIPART_CHECK(init.margin < 0 || (2 * init.margin < canvas_width && 2 * init.margin < canvas_height),
                   "margin ", init.margin, " leaves no room on a ", canvas_width, "x", canvas_height, " canvas");
  const at::Tensor kp = keypoints.detach().to(at::kCPU, at::kDouble).contiguous();
  const int64_t k = kp.size(0), n1 = init.order + 1;
  std::mt19937_64 rng(init.seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> cp(static_cast<size_t>(k * n1 * 2));
  const auto* p = kp.data_ptr<double>();
  for (int64_t i = 0; i < k; ++i) {
    double x = p[2 * i], y = p[2 * i + 1];
    for (int64_t j = 0; j < n1; ++j) {
      if (j > 0) {
        x += init.radius * (u(rng) - 0.5);
        y += init.radius * (u(rng) - 0.5);
      }
      cp[(i * n1 + j) * 2] = x;
      cp[(i * n1 + j) * 2 + 1] = y;
    }
  }
  if (init.margin >= 0)
    for (size_t i = 0; i < cp.size(); i += 2) {
      cp[i] = std::clamp(cp[i], init.margin, canvas_width - init.margin);
      cp[i + 1] = std::clamp(cp[i + 1], init.margin, canvas_height - init.margin);
    }
  BezierTrajectories t;
  t.keypoints = keypoints.detach().clone();
  t.control_points = at::tensor(cp, at::kDouble).reshape({k, n1, 2}).to(keypoints.options()).set_requires_grad(true);
  t.pin_start = init.pin_start;
  return t;
}

at::Tensor effective_control_points(const BezierTrajectories& traj) {
  ANICLIPART_CHECK(traj.control_points.defined() && traj.control_points.dim() == 3 &&
                       traj.control_points.size(2) == 2 && traj.control_points.size(1) >= 2,
                   "control_points must have shape [K, >=2, 2]");
  if (!traj.pin_start) return traj.control_points;
  ANICLIPART_CHECK(traj.keypoints.defined() && traj.keypoints.dim() == 2 &&
                       traj.keypoints.size(0) == traj.control_points.size(0) && traj.keypoints.size(1) == 2,
                   "keypoints must have shape [", traj.control_points.size(0), ", 2]");
  at::Tensor start = traj.keypoints.to(traj.control_points.options()).unsqueeze(1);
  return at::cat({start, traj.control_points.slice(1, 1)}, 1);
}

at::Tensor sample_trajectories(const BezierTrajectories& traj, const at::Tensor& t) {
  return sample_bezier(effective_control_points(traj), t);
}

void reset_start_points_(BezierTrajectories& traj) {
  at::NoGradGuard no_grad;
  traj.control_points.select(1, 0).copy_(traj.keypoints);
}

PerFramePoses init_per_frame(const at::Tensor& keypoints, int64_t poses, bool pin_first) {
  check_keypoints(keypoints);
  ANICLIPART_CHECK(poses >= 1, "poses must be >= 1, got ", poses);
  PerFramePoses p;
  p.keypoints = keypoints.detach().clone();
  p.offsets = at::zeros({poses, keypoints.size(0), 2}, keypoints.options()).set_requires_grad(true);
  p.pin_first = pin_first;
  return p;
}

at::Tensor per_frame_positions(const PerFramePoses& poses) {
  ANICLIPART_CHECK(poses.offsets.defined() && poses.offsets.dim() == 3 &&
                       poses.offsets.size(1) == poses.keypoints.size(0) && poses.offsets.size(2) == 2,
                   "offsets must have shape [Q, ", poses.keypoints.size(0), ", 2]");
  at::Tensor off = poses.offsets;
  if (poses.pin_first) off = at::cat({at::zeros_like(off.slice(0, 0, 1)), off.slice(0, 1)}, 0);
  return poses.keypoints.to(off.options()).unsqueeze(0) + off;
}

}  // namespace aniclipart::motion
