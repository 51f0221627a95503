// raster::render_scene: the forward of raster::rasterize on one frame, without autograd (the
// torch-free renderer, render_rgba.h, behind a tensor; its kernels run on LibTorch's threads).
#include <ATen/ATen.h>
#include <ATen/Parallel.h>

#include <algorithm>
#include <cmath>

#include "aniclipart/core/error.h"
#include "aniclipart/raster/rasterize.h"
#include "aniclipart/raster/render.h"
#include "aniclipart/raster/render_rgba.h"
#include "parallel.h"

namespace aniclipart::raster {

void use_aten_threads() {
  set_parallel_backend([](int64_t b, int64_t e, int64_t grain, const std::function<void(int64_t, int64_t)>& fn) {
    at::parallel_for(b, e, grain, fn);
  });
}

at::Tensor render_scene(const svg::Scene& scene, const RenderOptions& o) {
  use_aten_threads();
  RgbaImage img = render_scene_rgba(scene, o);
  return at::from_blob(img.pixels.data(), {o.height, o.width, 4}, at::kFloat).clone();
}

at::Tensor to_straight_rgba8(const at::Tensor& premultiplied) {
  ANICLIPART_CHECK(premultiplied.dim() == 3 && premultiplied.size(2) == 4 && premultiplied.scalar_type() == at::kFloat,
                   "image must be [H, W, 4] float32");
  use_aten_threads();
  at::Tensor src = premultiplied.contiguous();
  at::Tensor out = at::empty(src.sizes(), at::kByte);
  straight_rgba8(src.data_ptr<float>(), src.numel() / 4, out.data_ptr<uint8_t>());
  return out;
}

}  // namespace aniclipart::raster
