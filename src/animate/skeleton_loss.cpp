// Skeleton loss: per-pose MSE of bone lengths against the rest lengths, summed over poses.
#include "aniclipart/animate/skeleton_loss.h"

#include <ATen/ATen.h>

#include "aniclipart/core/error.h"

namespace aniclipart::animate {
namespace {

// ‖d‖ with a zero (not NaN) gradient at d = 0.
at::Tensor safe_norm(const at::Tensor& d) {
  const at::Tensor sq = (d * d).sum(-1);
  const at::Tensor pos = sq > 0;
  return at::where(pos, at::sqrt(at::where(pos, sq, at::ones_like(sq))), at::zeros_like(sq));
}

}  // namespace

at::Tensor skeleton_loss(const at::Tensor& poses, const at::Tensor& rest, const std::vector<std::array<int, 2>>& bones) {
  ANICLIPART_CHECK(poses.defined() && poses.dim() == 3 && poses.size(2) == 2, "poses must be #Q by #K by 2");
  ANICLIPART_CHECK(rest.defined() && rest.dim() == 2 && rest.size(0) == poses.size(1) && rest.size(1) == 2,
                   "rest keypoints must be #K by 2 with K = ", poses.size(1));
  if (bones.empty()) return at::zeros({}, poses.options());
  const int64_t k = poses.size(1);
  std::vector<int64_t> a, b;
  for (const auto& bone : bones) {
    ANICLIPART_CHECK(bone[0] >= 0 && bone[0] < k && bone[1] >= 0 && bone[1] < k, "bone (", bone[0], ", ", bone[1],
                     ") outside [0, ", k, ")");
    a.push_back(bone[0]);
    b.push_back(bone[1]);
  }
  const at::Tensor ia = at::tensor(a, at::kLong).to(poses.device()), ib = at::tensor(b, at::kLong).to(poses.device());
  const at::Tensor r = rest.to(poses.options()).detach();
  const at::Tensor rest_len = safe_norm(r.index_select(0, ia) - r.index_select(0, ib));            // B
  const at::Tensor len = safe_norm(poses.index_select(1, ia) - poses.index_select(1, ib));         // Q by B
  return (len - rest_len).pow(2).mean(1).sum();
}

}  // namespace aniclipart::animate
