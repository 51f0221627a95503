// The loop schedule's tensor helpers.
#include "aniclipart/motion/schedule_tensors.h"

#include <ATen/ATen.h>

#include "aniclipart/core/error.h"

namespace aniclipart::motion {

at::Tensor pose_times_tensor(const LoopSchedule& schedule, const at::TensorOptions& options) {
  return at::tensor(schedule.pose_times, at::kDouble).to(options);
}

at::Tensor expand_to_frames(const at::Tensor& per_pose, const LoopSchedule& schedule) {
  ANICLIPART_CHECK(per_pose.defined() && per_pose.dim() >= 1 && per_pose.size(0) == schedule.num_poses,
                   "per_pose must have ", schedule.num_poses, " rows (one per pose), got ",
                   per_pose.defined() ? per_pose.sizes() : at::IntArrayRef{});
  at::Tensor idx = at::tensor(schedule.frame_pose, at::kLong).to(per_pose.device());
  return per_pose.index_select(0, idx);
}

}  // namespace aniclipart::motion
