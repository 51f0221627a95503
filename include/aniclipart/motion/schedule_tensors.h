// A loop schedule applied to tensors: the pose times, and per-pose values expanded to frames.
#pragma once

#include <ATen/core/Tensor.h>

#include "aniclipart/motion/loop_schedule.h"

namespace aniclipart::motion {

/// Sample times of the schedule as a #Q tensor with `options` (dtype, device).
at::Tensor pose_times_tensor(const LoopSchedule& schedule, const at::TensorOptions& options);

/// Expands per-pose values (#Q by …, e.g. keypoints [Q, K, 2] or frames [Q, H, W, 4]) to the #N
/// frames of the schedule (index_select along dim 0: repeated frames share the pose's graph, so
/// their gradients add up).
at::Tensor expand_to_frames(const at::Tensor& per_pose, const LoopSchedule& schedule);

}  // namespace aniclipart::motion
