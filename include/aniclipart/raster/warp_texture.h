// Differentiable textured-mesh warp (the bitmap route, docs/rendering.md "Bitmap clipart"): each
// frame is a source texture carried through a deformed triangle mesh — linear texture mapping per
// triangle, bilinear sampling in premultiplied alpha — batched over frames, multi-threaded on the
// CPU, with the exact gradient of the point-sampled image with respect to the deformed vertices
// (and, optionally, the texture).
#pragma once

#include <ATen/core/Tensor.h>

#include "aniclipart/raster/warp_texture_options.h"

namespace aniclipart::raster {

/// Warps `texture` through the mesh for F frames.
///  texture:       [H_t, W_t, 4] premultiplied RGBA, float32 or float64 (the dtype of `vertices`), CPU;
///                 texel (i, j) has its centre at texture point (i + ½, j + ½); outside it is transparent.
///  rest_vertices: #V by 2, canvas pixels, any floating dtype: where each vertex samples the texture
///                 (held constant: no gradient).
///  faces:         #T by 3 int64 vertex indices (either orientation; degenerate triangles cover nothing).
///  vertices:      #F by #V by 2 deformed vertices, canvas pixels (x right, y down), float32 or float64.
/// Returns #F by H by W by 4 premultiplied RGBA of the vertices' dtype.
/// Coverage: output pixel (x, y) takes the triangle containing its centre ((x + ½, y + ½) / output_scale
/// in canvas px), top-left fill rule on shared edges, so a pixel belongs to exactly one triangle of a
/// watertight mesh; where deformed triangles overlap (fold-overs), the lowest triangle index wins;
/// pixels in no triangle are transparent. No antialiasing at the mesh boundary: a rig's mesh reaches
/// past the silhouette (rig::rig_bitmap), so the texture's own transparent border carries the edge.
/// Colour: the pixel centre's barycentric coordinates in the deformed triangle give a texture point
/// (the same combination of the rest vertices' texture points), sampled bilinearly.
/// Gradients (autograd): w.r.t. `vertices`, the exact derivative of this point-sampled image with
/// each pixel's triangle held fixed (through its barycentric, hence texture, coordinates); the
/// terms from pixels changing triangle are ignored (they vanish where the mapping is continuous
/// across shared edges and the texture is transparent at the mesh boundary); w.r.t. `texture` when
/// it requires grad (bilinear weights scattered back). The backward pass is not itself differentiable.
/// Devices: all tensors on the CPU, or (raster::has_cuda_kernels()) all on one CUDA device, where
/// every frame is warped at once by the device kernels (same results).
/// Throws Error(Usage) for bad shapes, dtypes, devices or sizes, and for face indices out of range.
at::Tensor warp_texture(const at::Tensor& texture, const at::Tensor& rest_vertices, const at::Tensor& faces,
                        const at::Tensor& vertices, const WarpTextureOptions& options);

/// Straight 8-bit RGBA [H, W, 4] uint8 (as PNG files store it) → premultiplied [H, W, 4] of `dtype`
/// (float32 or float64) in [0, 1]: the inverse of raster::to_straight_rgba8 up to rounding.
at::Tensor texture_from_straight_rgba8(const at::Tensor& rgba8, at::ScalarType dtype);

}  // namespace aniclipart::raster
