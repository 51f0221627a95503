// Filter effects on the plain renderer (no LibTorch): feGaussianBlur, feOffset, feFlood, feMerge on
// premultiplied float images, and the scene pass that replaces each filtered group by a picture of
// its filtered rendering. docs/rendering.md "Filters".
#pragma once

#include <cstdint>
#include <vector>

#include "aniclipart/raster/render_options.h"
#include "aniclipart/raster/render_rgba.h"
#include "aniclipart/svg/scene.h"

namespace aniclipart::raster {

/// Gaussian blur of a premultiplied RGBA image in place, std deviations in pixels (0: none that
/// way). σ ≥ 2: three successive box blurs of width d = ⌊σ·3·√(2π)/4 + ½⌋ (SVG's approximation,
/// as librsvg and browsers); below: the sampled Gaussian kernel, radius ⌈3σ⌉. Pixels outside the
/// image are transparent.
void gaussian_blur(RgbaImage& image, double std_dev_x, double std_dev_y);

/// The same blur on `planes` single-channel w × h planes stored one after another (a [F, 4, H, W]
/// tensor's data), in place; with `adjoint` its transpose (the passes reversed and their windows
/// mirrored), which maps an image gradient to its input's gradient. float or double.
template <typename T>
void blur_planes(T* data, int64_t planes, int w, int h, double std_dev_x, double std_dev_y, bool adjoint);

/// Runs `filter`'s primitives on `source` (premultiplied sRGB, the filter region's pixels; pixel
/// (0, 0) at output pixel (x0, y0)). `to_output` maps canvas pixels to output pixels (its scale
/// sizes blurs, offsets and places subregions, which are relative to `region_origin`, the filter
/// region's top-left corner in canvas pixels). Returns the last primitive's result, premultiplied sRGB,
/// the size of `source`.
RgbaImage run_filter(const svg::Filter& filter, const RgbaImage& source, int x0, int y0, const svg::Affine& to_output,
                     svg::Vec2 region_origin);

/// The filter region of group `group` (a filtered group) in canvas pixels: the control-point box
/// of its paths grown by the filter's margins. Empty (x0 > x1) when the group has no points.
void filter_region(const svg::Scene& scene, int group, double& x0, double& y0, double& x1, double& y1);

/// `scene` with every filtered group (innermost first) replaced by one rectangle path filled with
/// the picture of its filtered rendering for `options` (output pixels, so the picture's texels are
/// the output pixels), drawn with the group's opacity inside the group's parent. A scene without
/// filters is returned unchanged.
svg::Scene resolve_filters(const svg::Scene& scene, const RenderOptions& options);

}  // namespace aniclipart::raster
