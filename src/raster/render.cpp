// raster::render_scene: the forward of raster::rasterize on one frame, without autograd.
#include <ATen/ATen.h>
#include <ATen/Parallel.h>

#include <algorithm>
#include <cmath>

#include "aniclipart/core/error.h"
#include "aniclipart/raster/rasterize.h"
#include "aniclipart/raster/render.h"
#include "rasterize_cpu.h"

namespace aniclipart::raster {

RenderOptions fit_options(const svg::Scene& scene, int width, int height) {
  RenderOptions o;
  o.width = width;
  o.height = height;
  const double sx = scene.width > 0 ? width / scene.width : 1, sy = scene.height > 0 ? height / scene.height : 1;
  o.view = svg::Affine::scale(sx, sy);
  return o;
}

at::Tensor render_scene(const svg::Scene& scene, const RenderOptions& o) {
  const RasterLayout layout = make_layout(scene, o);
  const at::Tensor points = scene_points(scene, o.view, at::kFloat);
  const at::Tensor colors = layer_colors(scene, layout, at::kFloat);
  at::Tensor out = at::empty({o.height, o.width, 4}, at::kFloat);
  rasterize_forward_cpu<float>(layout, points.data_ptr<float>(), colors.data_ptr<float>(), out.data_ptr<float>());
  return out;
}

at::Tensor to_straight_rgba8(const at::Tensor& premultiplied) {
  ANICLIPART_CHECK(premultiplied.dim() == 3 && premultiplied.size(2) == 4 && premultiplied.scalar_type() == at::kFloat,
                   "image must be [H, W, 4] float32");
  at::Tensor src = premultiplied.contiguous();
  at::Tensor out = at::empty(src.sizes(), at::kByte);
  const float* s = src.data_ptr<float>();
  uint8_t* d = out.data_ptr<uint8_t>();
  const int64_t n = src.numel() / 4;
  at::parallel_for(0, n, 4096, [&](int64_t b, int64_t e) {
    for (int64_t i = b; i < e; ++i) {
      const float a = std::clamp(s[4 * i + 3], 0.0f, 1.0f);
      for (int c = 0; c < 3; ++c) {
        const float v = a > 0 ? std::clamp(s[4 * i + c] / a, 0.0f, 1.0f) : 0.0f;
        d[4 * i + c] = static_cast<uint8_t>(std::lround(v * 255.0f));
      }
      d[4 * i + 3] = static_cast<uint8_t>(std::lround(a * 255.0f));
    }
  });
  return out;
}

}  // namespace aniclipart::raster
