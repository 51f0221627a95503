// Bernstein matrices and batched Bézier sampling.
#include "aniclipart/motion/bezier.h"

#include <ATen/ATen.h>

#include "aniclipart/core/error.h"

namespace aniclipart::motion {

at::Tensor bernstein_matrix(const at::Tensor& t, int order) {
  ANICLIPART_CHECK(order >= 1, "order must be >= 1, got ", order);
  ANICLIPART_CHECK(t.defined() && t.dim() == 1 && at::isFloatingType(t.scalar_type()),
                   "t must be a 1-D floating tensor");
  std::vector<double> binom(order + 1, 1.0);
  for (int i = 1; i <= order; ++i) binom[i] = binom[i - 1] * (order - i + 1) / i;
  at::Tensor i = at::arange(order + 1, t.options());                 // [n+1]
  at::Tensor c = at::tensor(binom, at::kDouble).to(t.options());     // [n+1]
  at::Tensor tt = t.unsqueeze(1);                                    // [F, 1]
  // pow(0, 0) = 1, so the end points are exact.
  return c * at::pow(tt, i) * at::pow(1 - tt, order - i);
}

at::Tensor sample_bezier(const at::Tensor& control, const at::Tensor& t) {
  ANICLIPART_CHECK(control.defined() && control.dim() == 3 && control.size(1) >= 2 && control.size(2) == 2,
                   "control must have shape [K, >=2, 2], got ",
                   control.defined() ? control.sizes() : at::IntArrayRef{});
  ANICLIPART_CHECK(at::isFloatingType(control.scalar_type()), "control must be a floating tensor");
  const int64_t k = control.size(0), n1 = control.size(1);
  at::Tensor b = bernstein_matrix(t.to(control.scalar_type()), static_cast<int>(n1 - 1));  // [F, n+1]
  at::Tensor cp = control.permute({1, 0, 2}).reshape({n1, k * 2});                     // [n+1, 2K]
  return at::matmul(b, cp).reshape({t.size(0), k, 2});
}

}  // namespace aniclipart::motion
