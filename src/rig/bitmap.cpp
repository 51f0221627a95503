// Bitmap rigs → raster::warp_texture inputs (rig/bitmap.h).
#include "aniclipart/rig/bitmap.h"

#include <ATen/ATen.h>

#include <cmath>
#include <vector>

#include "aniclipart/core/error.h"

namespace aniclipart::rig {

BitmapMesh bitmap_mesh(const Rig& rig, at::ScalarType dtype, double output_scale) {
  ANICLIPART_CHECK(is_bitmap_rig(rig), "the rig was not made from a bitmap");
  ANICLIPART_CHECK(rig.layers.size() == 1, "a bitmap rig has one layer, this one has ", rig.layers.size());
  const imageio::ImageRgba8& img = rig.bitmap.image;
  ANICLIPART_CHECK(img.width > 0 && img.height > 0 &&
                       img.pixels.size() == static_cast<size_t>(img.width) * img.height * 4,
                   "the bitmap rig has no image");
  ANICLIPART_CHECK(output_scale > 0 && std::isfinite(output_scale), "output_scale must be positive");
  const Mesh& mesh = rig.layers[0].mesh;
  BitmapMesh b;
  const at::Tensor px = at::from_blob(const_cast<uint8_t*>(img.pixels.data()), {img.height, img.width, 4}, at::kByte);
  b.texture = raster::texture_from_straight_rgba8(px, dtype);
  std::vector<double> v;
  for (const auto& p : mesh.vertices) v.push_back(p.x), v.push_back(p.y);
  b.rest_vertices = at::tensor(v, at::kDouble).reshape({static_cast<int64_t>(mesh.vertices.size()), 2});
  std::vector<int64_t> f;
  for (const auto& t : mesh.triangles) f.insert(f.end(), {t[0], t[1], t[2]});
  b.faces = at::tensor(f, at::kLong).reshape({static_cast<int64_t>(mesh.triangles.size()), 3});
  b.options.width = static_cast<int>(std::lround(rig.width * output_scale));
  b.options.height = static_cast<int>(std::lround(rig.height * output_scale));
  b.options.output_scale = output_scale;
  b.options.texture_scale = rig.bitmap.texture_scale;
  b.options.texture_offset_x = rig.bitmap.texture_offset_x;
  b.options.texture_offset_y = rig.bitmap.texture_offset_y;
  return b;
}

at::Tensor render_bitmap_frames(const Rig& rig, const at::Tensor& vertices, double output_scale) {
  const BitmapMesh b = bitmap_mesh(rig, vertices.scalar_type(), output_scale);
  return raster::warp_texture(b.texture, b.rest_vertices, b.faces, vertices, b.options);
}

}  // namespace aniclipart::rig
