// An animation's trajectories as tensors (the optimisation and the tensor playback use them).
#pragma once

#include <ATen/core/Tensor.h>

#include "aniclipart/anim/animation.h"

namespace aniclipart::anim {

/// The trajectory as a float64 CPU tensor of its shape (a copy).
at::Tensor trajectory_tensor(const Trajectory& trajectory);

/// A rank-3 floating tensor (any device) → Trajectory (float64 values, row-major).
/// Throws aniclipart::Error(Usage) for another rank or an integer tensor.
Trajectory trajectory_from_tensor(const at::Tensor& t);

}  // namespace aniclipart::anim
