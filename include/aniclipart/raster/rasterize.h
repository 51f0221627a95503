// Differentiable rasterization of a scene's paths, batched over frames: exact box-filter coverage
// with the exact (noise-free) boundary gradient, with respect to every path point and every layer
// colour. The forward is the renderer behind raster::render_scene.
#pragma once

#include <ATen/core/Tensor.h>

#include <cstdint>
#include <vector>

#include "aniclipart/raster/layout.h"
#include "aniclipart/raster/render.h"
#include "aniclipart/svg/scene.h"

namespace aniclipart::raster {

/// The scene's path points in output pixels (options.view applied), in path, contour, point order:
/// [N, 2] of `dtype` (float32 or float64), CPU. N = RasterLayout::point_count.
at::Tensor scene_points(const svg::Scene& scene, const svg::Affine& view, at::ScalarType dtype);

/// Each layer's colour: [L, 4] straight RGBA of `dtype`, alpha including fill-/stroke-opacity and
/// the element opacity. For gradient layers the RGB entries are unused and alpha multiplies the
/// gradient.
at::Tensor layer_colors(const svg::Scene& scene, const RasterLayout& layout, at::ScalarType dtype);

/// True when this build has the CUDA kernels (built against a LibTorch with CUDA, with nvcc).
bool has_cuda_kernels();

/// Renders F frames. `points` [F, N, 2] (output pixels), `colors` [L, 4]; both float32 or both
/// float64, both on the CPU or (has_cuda_kernels()) both on one CUDA device: the geometry
/// (flattening, stroke outlines) is then built on the host and the coverage, compositing and
/// their backward run on the GPU, all frames at once. Returns [F, H, W, 4] premultiplied RGBA of
/// the same dtype and device. Differentiable with
/// respect to `points` and `colors` (autograd): the geometric gradient is the exact derivative of
/// the box-filtered coverage (Reynolds transport on each edge piece inside each pixel); dash
/// positions along a stroke are held fixed when differentiating.
at::Tensor rasterize(const RasterLayout& layout, const at::Tensor& points, const at::Tensor& colors);

}  // namespace aniclipart::raster
