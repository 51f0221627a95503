// The static structure of a scene for rasterization: paths' point spans, paint layers and groups
// (no LibTorch; the moving parts, points and colours, are plain arrays or tensors).
#pragma once

#include <cstdint>
#include <vector>

#include "aniclipart/raster/render_options.h"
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
  bool gradient = false;             ///< true: paint is sampled per pixel (a gradient or a picture)
  svg::Paint paint;                  ///< the paint, gradients and pictures mapped to output pixels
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

/// The scene's path points in output pixels (options.view applied), in path, contour, point
/// order, as N × 2 values (x, y). N = RasterLayout::point_count.
template <typename T>
std::vector<T> scene_point_values(const svg::Scene& scene, const svg::Affine& view);

/// Each layer's colour as L × 4 straight RGBA values (see raster::layer_colors).
template <typename T>
std::vector<T> layer_color_values(const svg::Scene& scene, const RasterLayout& layout);

}  // namespace aniclipart::raster
