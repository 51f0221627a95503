// warp_scene: per-frame copies of a scene with warped points.
#include "aniclipart/deform/warp_scene.h"

#include <ATen/ATen.h>

#include "aniclipart/core/error.h"

namespace aniclipart::deform {

std::vector<svg::Scene> warp_scene(const svg::Scene& scene, const at::Tensor& points) {
  const int64_t np = scene_point_count(scene);
  ANICLIPART_CHECK(points.defined() && points.dim() == 3 && points.size(1) == np && points.size(2) == 2 &&
                       at::isFloatingType(points.scalar_type()),
                   "points must be a floating tensor of shape [Fr, ", np, ", 2], got ",
                   points.defined() ? points.sizes() : at::IntArrayRef{});
  const at::Tensor pts = points.detach().to(at::kCPU, at::kDouble).contiguous();
  const auto* p = pts.data_ptr<double>();
  std::vector<svg::Scene> out;
  out.reserve(points.size(0));
  for (int64_t f = 0; f < points.size(0); ++f) out.push_back(warp_scene_frame(scene, p + f * np * 2));
  return out;
}

}  // namespace aniclipart::deform
