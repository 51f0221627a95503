// Differentiable rendering of a scene with filter effects (feGaussianBlur, feOffset, feFlood,
// feMerge): the paint order is cut into stages at each top-level filtered group; every stage is
// rasterized (raster::rasterize), a filtered stage is then filtered per frame with tensor
// operations, and the stages are composited in order ("over"). docs/rendering.md "Filters".
#pragma once

#include <ATen/core/Tensor.h>

#include <string>
#include <vector>

#include "aniclipart/raster/layout.h"
#include "aniclipart/raster/render_options.h"
#include "aniclipart/svg/scene.h"

namespace aniclipart::raster {

/// One stage: a run of consecutive scene paths (points [point_first, point_first + point_count)
/// of the scene's point array), rasterized together, filtered when `filter` is set.
struct FilterStage {
  RasterLayout layout;
  at::Tensor colors;               ///< [L, 4] float32 layer colours of this stage
  int64_t point_first = 0, point_count = 0;
  bool filtered = false;
  svg::Filter filter;              ///< filtered stages
  float opacity = 1;               ///< filtered stages: the group's opacity (applied after the filter)
};

/// The stages of a scene for rendering with `options`.
struct FilteredLayout {
  int width = 0, height = 0;
  svg::Affine view;                ///< canvas → output pixels (sizes blurs, offsets, margins)
  std::vector<FilterStage> stages;
  int64_t point_count = 0;
  /// Filters the differentiable path leaves out (a filtered group nested inside a composited
  /// group is drawn unfiltered here), one line each; the plain renderer applies them.
  std::vector<std::string> warnings;
};

/// Builds the stages. A scene without filters gives one stage equal to make_layout(scene, options).
FilteredLayout make_filtered_layout(const svg::Scene& scene, const RenderOptions& options);

/// Renders F frames: `points` [F, N, 2] output pixels (float32 or float64, CPU or — with the CUDA
/// kernels — CUDA), N = layout.point_count. Returns [F, H, W, 4] premultiplied RGBA of that dtype. Differentiable
/// w.r.t. `points` (autograd): each stage's rasterization gives the exact boundary gradient, and
/// the filter is a composition of tensor operations (separable box/Gaussian convolutions, colour
/// space conversion, integer shifts, "over") whose exact derivative autograd takes; the filter
/// region (the content's box grown by the filter's margins, measured per frame) and the integer
/// offsets are piecewise constant in the points and held fixed when differentiating.
at::Tensor rasterize_filtered(const FilteredLayout& layout, const at::Tensor& points);

}  // namespace aniclipart::raster
