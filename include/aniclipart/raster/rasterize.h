// Differentiable rasterization of a scene's paths, batched over frames: exact box-filter coverage
// with the exact (noise-free) boundary gradient, with respect to every path point and every layer
// colour. The forward is the renderer behind raster::render_scene.
#pragma once

#include <ATen/core/Tensor.h>

#include <cstdint>
#include <vector>

#include "aniclipart/raster/render.h"
#include "aniclipart/svg/scene.h"

namespace aniclipart::raster {

/// A subpath's points inside the flat point array: points[first, first + count), 1 + 3·n of them.
struct ContourSpan {
  int64_t first = 0, count = 0;
  bool closed = false;
};

/// One thing to paint: the fill or the stroke of a path, in paint order.
struct LayerSpec {
  int path = 0;                      ///< index into RasterLayout::paths (= the scene's path index)
  bool stroke = false;
  int group = -1;                    ///< innermost opacity group (index into groups), or −1
  svg::FillRule fill_rule = svg::FillRule::NonZero;
  svg::StrokeStyle stroke_style;     ///< output pixels
  bool gradient = false;             ///< true: paint is a gradient (geometry below, output pixels)
  svg::Paint paint;                  ///< the paint, gradients mapped to output pixels
};

/// A group of the layout: a scene OpacityGroup, or the group of one element painted with both fill
/// and stroke and opacity below 1.
struct GroupSpec {
  float opacity = 1;
  int parent = -1;
  svg::OpacityGroup::Role role = svg::OpacityGroup::Role::Content;
  bool has_mask = false;  ///< true: one child group is this group's mask (it multiplies this one)
};

/// The static structure of a scene for rasterization; the moving parts (points, colours) are tensors.
struct RasterLayout {
  int width = 0, height = 0;
  double tolerance = 0.02;                       ///< flattening tolerance, output pixels
  int fixed_pieces = 0;                          ///< > 0: every cubic becomes this many pieces (a smooth
                                                 ///< function of the points); 0: adaptive to `tolerance`
  svg::Rgba background{0, 0, 0, 0};
  std::vector<std::vector<ContourSpan>> paths;   ///< per scene path
  std::vector<LayerSpec> layers;
  std::vector<GroupSpec> groups;
  int64_t point_count = 0;
};

/// Builds the layout of `scene` for `options` (size, view, background, tolerance). Layers are the
/// visible fills and strokes; an element with both and an opacity below 1 becomes an opacity group.
RasterLayout make_layout(const svg::Scene& scene, const RenderOptions& options);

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
