// From a bitmap rig (rig::rig_bitmap, or rig.json with "source": {"kind": "png"}) to the inputs of
// raster::warp_texture: texture, rest vertices, faces and the canvas/texture placement.
#pragma once

#include <ATen/core/Tensor.h>

#include "aniclipart/raster/warp_texture.h"
#include "aniclipart/rig/rig.h"

namespace aniclipart::rig {

/// A bitmap rig's single mesh, ready for raster::warp_texture.
struct BitmapMesh {
  at::Tensor texture;                   ///< [H_t, W_t, 4] premultiplied RGBA of `dtype`, the full-resolution image
  at::Tensor rest_vertices;             ///< #V by 2 float64, canvas pixels (layer 0's mesh vertices)
  at::Tensor faces;                     ///< #T by 3 int64
  raster::WarpTextureOptions options;   ///< output = the canvas at `output_scale`, the texture placement
};

/// Builds the warp inputs of a bitmap rig; the output grid is the canvas × `output_scale`
/// (rounded to whole pixels). Throws Error(Usage) for a rig that is not a bitmap rig, has no
/// image, or does not have exactly one layer.
BitmapMesh bitmap_mesh(const Rig& rig, at::ScalarType dtype = at::kFloat, double output_scale = 1);

/// Renders F frames of a bitmap rig: `vertices` #F by #V by 2 (canvas px, e.g. deform::arap_solve of
/// layer 0; float32 or float64) → #F by H by W by 4 premultiplied, the dtype of `vertices`
/// (raster::warp_texture, differentiable w.r.t. `vertices`).
at::Tensor render_bitmap_frames(const Rig& rig, const at::Tensor& vertices, double output_scale = 1);

}  // namespace aniclipart::rig
