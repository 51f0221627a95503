// warp_texture_rgba: the warp's CPU forward kernel behind plain arrays.
#include "aniclipart/raster/warp_texture_rgba.h"

#include <cmath>

#include "aniclipart/core/error.h"
#include "warp_texture_cpu.h"

namespace aniclipart::raster {

RgbaImage premultiplied_texture(const uint8_t* rgba8, int width, int height) {
  ANICLIPART_CHECK(width > 0 && height > 0, "texture size must be positive, got ", width, "x", height);
  RgbaImage t;
  t.width = width, t.height = height;
  const size_t n = static_cast<size_t>(width) * height;
  t.pixels.resize(4 * n);
  for (size_t i = 0; i < n; ++i) {
    const double a = rgba8[4 * i + 3] / 255.0;
    for (int c = 0; c < 3; ++c) t.pixels[4 * i + c] = static_cast<float>(rgba8[4 * i + c] / 255.0 * a);
    t.pixels[4 * i + 3] = static_cast<float>(a);
  }
  return t;
}

std::vector<RgbaImage> warp_texture_frames(const RgbaImage& texture, const std::vector<double>& rest_vertices,
                                           const std::vector<int64_t>& faces,
                                           const std::vector<std::vector<double>>& frame_vertices,
                                           const WarpTextureOptions& o) {
  check_warp_options(o);
  ANICLIPART_CHECK(texture.width > 0 && texture.height > 0 && texture.width <= (1 << 15) &&
                       texture.height <= (1 << 15) &&
                       texture.pixels.size() == static_cast<size_t>(texture.width) * texture.height * 4,
                   "texture must be 1..32768 pixels per side with 4 channels");
  const int64_t nv = static_cast<int64_t>(rest_vertices.size() / 2);
  ANICLIPART_CHECK(nv > 0 && rest_vertices.size() % 2 == 0, "rest_vertices must be a non-empty #V by 2 array");
  ANICLIPART_CHECK(faces.size() % 3 == 0, "faces must be a #T by 3 array");
  for (const int64_t v : faces)
    ANICLIPART_CHECK(v >= 0 && v < nv, "face indices must lie in [0, ", nv, "), got ", v);
  for (const auto& fv : frame_vertices)
    ANICLIPART_CHECK(fv.size() == rest_vertices.size(), "every frame must have ", nv, " vertices, got ", fv.size() / 2);
  std::vector<float> rest_uv(rest_vertices.size()), vertices;
  for (int64_t v = 0; v < nv; ++v) {
    rest_uv[2 * v] = static_cast<float>(rest_vertices[2 * v] * o.texture_scale + o.texture_offset_x);
    rest_uv[2 * v + 1] = static_cast<float>(rest_vertices[2 * v + 1] * o.texture_scale + o.texture_offset_y);
  }
  vertices.reserve(frame_vertices.size() * rest_vertices.size());
  for (const auto& fv : frame_vertices)
    for (const double x : fv) vertices.push_back(static_cast<float>(x));
  WarpGrid g;
  g.width = o.width, g.height = o.height, g.output_scale = o.output_scale;
  g.tex_width = texture.width, g.tex_height = texture.height;
  g.vertex_count = nv, g.face_count = static_cast<int64_t>(faces.size() / 3);
  g.frames = static_cast<int64_t>(frame_vertices.size());
  const size_t pixels = static_cast<size_t>(o.width) * o.height;
  std::vector<float> out(pixels * 4 * frame_vertices.size());
  std::vector<int32_t> ids(pixels * frame_vertices.size());
  if (g.frames > 0)
    warp_texture_forward_cpu<float>(g, texture.pixels.data(), rest_uv.data(), faces.data(), vertices.data(),
                                    out.data(), ids.data());
  std::vector<RgbaImage> frames(frame_vertices.size());
  for (size_t f = 0; f < frames.size(); ++f) {
    frames[f].width = o.width, frames[f].height = o.height;
    frames[f].pixels.assign(out.begin() + f * pixels * 4, out.begin() + (f + 1) * pixels * 4);
  }
  return frames;
}

}  // namespace aniclipart::raster
