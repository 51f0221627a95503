#include "aniclipart/raster/render_rgba.h"

#include <algorithm>
#include <cmath>

#include "aniclipart/raster/filters.h"
#include "aniclipart/raster/layout.h"
#include "parallel.h"
#include "rasterize_cpu.h"

namespace aniclipart::raster {

RgbaImage render_scene_rgba(const svg::Scene& filtered, const RenderOptions& o) {
  if (!filtered.filters.empty()) return render_scene_rgba(resolve_filters(filtered, o), o);
  const svg::Scene& scene = filtered;
  const RasterLayout layout = make_layout(scene, o);
  const std::vector<float> points = scene_point_values<float>(scene, o.view);
  const std::vector<float> colors = layer_color_values<float>(scene, layout);
  RgbaImage img;
  img.width = o.width;
  img.height = o.height;
  img.pixels.assign(static_cast<size_t>(o.width) * o.height * 4, 0.0f);
  rasterize_forward_cpu<float>(layout, points.data(), colors.data(), img.pixels.data());
  return img;
}

void straight_rgba8(const float* s, int64_t n, uint8_t* d) {
  parallel_for(0, n, 4096, [&](int64_t b, int64_t e) {
    for (int64_t i = b; i < e; ++i) {
      const float a = std::clamp(s[4 * i + 3], 0.0f, 1.0f);
      for (int c = 0; c < 3; ++c) {
        const float v = a > 0 ? std::clamp(s[4 * i + c] / a, 0.0f, 1.0f) : 0.0f;
        d[4 * i + c] = static_cast<uint8_t>(std::lround(v * 255.0f));
      }
      d[4 * i + 3] = static_cast<uint8_t>(std::lround(a * 255.0f));
    }
  });
}

std::vector<uint8_t> to_straight_rgba8(const RgbaImage& image) {
  std::vector<uint8_t> out(image.pixels.size());
  straight_rgba8(image.pixels.data(), static_cast<int64_t>(image.pixels.size() / 4), out.data());
  return out;
}

}  // namespace aniclipart::raster
