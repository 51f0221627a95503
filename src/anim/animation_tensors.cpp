// Trajectory ↔ tensor.
#include "aniclipart/anim/animation_tensors.h"

#include <ATen/ATen.h>

#include "aniclipart/core/error.h"

namespace aniclipart::anim {

at::Tensor trajectory_tensor(const Trajectory& t) {
  return at::tensor(t.values, at::kDouble).reshape({t.size(0), t.size(1), t.size(2)});
}

Trajectory trajectory_from_tensor(const at::Tensor& t) {
  ANICLIPART_CHECK(t.defined() && t.dim() == 3 && at::isFloatingType(t.scalar_type()),
                   "a trajectory must be a rank-3 floating tensor, got ", t.defined() ? t.sizes() : at::IntArrayRef{});
  const at::Tensor c = t.detach().to(at::kCPU, at::kDouble).contiguous();
  Trajectory out;
  out.shape = {c.size(0), c.size(1), c.size(2)};
  out.values.assign(c.data_ptr<double>(), c.data_ptr<double>() + c.numel());
  return out;
}

}  // namespace aniclipart::anim
