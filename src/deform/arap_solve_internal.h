// Internal: arap_solve with a choice of per-edge implementation, for tests that compare them.
#pragma once

#include <ATen/core/Tensor.h>

#include "aniclipart/deform/arap.h"

namespace aniclipart::deform::detail {

/// As arap_solve; `use_kernel` selects the raw-loop CPU kernel (true, CPU only) or the tensor-op
/// path that any device runs (false).
at::Tensor arap_solve_impl(const ARAPData& data, const at::Tensor& targets, bool use_kernel);

}  // namespace aniclipart::deform::detail
