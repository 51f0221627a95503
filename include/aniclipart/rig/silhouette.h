// Silhouette: the scene's coverage rendered at a multiple of the canvas, thresholded, traced into
// outline polygons with holes (OpenCV findContours RETR_CCOMP), simplified (Douglas–Peucker),
// oriented for CGAL and mapped back to canvas pixels (x right, y down).
#pragma once

#include <cstdint>
#include <vector>

#include "aniclipart/imageio/png.h"
#include "aniclipart/rig/outline.h"
#include "aniclipart/svg/scene.h"

namespace aniclipart::rig {

/// A binary raster over the canvas: mask pixel (col, row) covers canvas points
/// ((col, row) − offset) / scale … ((col + 1, row + 1) − offset) / scale.
struct Mask {
  int width = 0, height = 0;    ///< pixels
  double scale = 2;             ///< mask pixels per canvas pixel
  double offset_x = 0, offset_y = 0;  ///< mask pixel coordinates of the canvas origin
  std::vector<uint8_t> pixels;  ///< width·height bytes, row-major, 0 or 255
  svg::Vec2 to_canvas(double col, double row) const { return {(col - offset_x) / scale, (row - offset_y) / scale}; }
  svg::Vec2 to_mask(svg::Vec2 p) const { return {p.x * scale + offset_x, p.y * scale + offset_y}; }
};

struct SilhouetteOptions {
  double scale = 2;          ///< render at scale × the canvas (AniClipart: 512 for a 256 canvas)
  double threshold = 0.5;    ///< coverage above this is foreground
  double margin = 8;         ///< extra canvas pixels around the canvas and every path point
};

/// Renders the coverage of `paths` (indices into scene.paths; empty = all) into a mask. Paints are
/// replaced by opaque black first, so translucent and gradient-filled shapes count fully; invisible
/// ones (fill and stroke none) do not. The mask spans the canvas and the bounding box of every path
/// point of those paths plus `margin`; the scale is lowered if that would exceed 4096 pixels a side.
Mask render_silhouette(const svg::Scene& scene, const std::vector<int>& paths, const SilhouetteOptions& options);

/// The silhouette of a bitmap: mask pixels whose centre, mapped to the canvas and then to the image
/// (texture point = canvas point · texture_scale + offset; texel (i, j) centred at (i + ½, j + ½)),
/// has a bilinearly interpolated alpha above `options.threshold` (outside the image: transparent).
/// The mask spans the canvas_width × canvas_height canvas plus `options.margin` at `options.scale`.
Mask alpha_silhouette(const imageio::ImageRgba8& image, double texture_scale, double texture_offset_x,
                      double texture_offset_y, double canvas_width, double canvas_height,
                      const SilhouetteOptions& options);

/// Traces the mask's connected regions into outline polygons: outer rings and holes from
/// findContours(RETR_CCOMP, CHAIN_APPROX_NONE), approxPolyDP with `epsilon` (canvas pixels),
/// consecutive duplicates removed, outer rings CCW and holes CW, contour pixel centres mapped to
/// canvas pixels ((p + ½ − offset) / scale). Regions with area below `min_region_area` and holes
/// below `min_hole_area` (canvas px²) are dropped (a dropped hole is filled). Rings that are not simple after simplification are re-simplified with a smaller
/// epsilon (down to the raw contour); a polygon that stays non-simple is returned as is and is
/// reported by `ring_is_simple`.
std::vector<OutlinePolygon> trace_outlines(const Mask& mask, double epsilon, double min_region_area,
                                           double min_hole_area);

/// Morphological opening with a (2r+1)² square: removes spurs and necks thinner than about 2r+1
/// mask pixels, so the traced rings do not touch themselves.
Mask open_mask(const Mask& mask, int radius);

/// Morphological closing with a disk of `radius` mask pixels: fills cracks and pin holes thinner than
/// about 2·radius + 1 pixels (they would give the mesher slivers it cannot refine), never removes
/// foreground.
Mask close_mask(const Mask& mask, int radius);

/// Grows the mask by a disk of `radius` mask pixels (OpenCV dilate, elliptic kernel).
Mask dilate_mask(const Mask& mask, int radius);

/// Sets to foreground, in the mask: the convex hull of every cubic segment's four points and a disk
/// of `radius` mask pixels about every listed point. Points are canvas pixels.
void cover_points(Mask& mask, const std::vector<svg::Contour>& contours, const std::vector<svg::Vec2>& points,
                  double radius);

/// Euclidean distance, in canvas pixels, from canvas point `p` to the nearest foreground pixel centre
/// of the mask (0 when `p` falls on a foreground pixel).
double distance_to_foreground(const Mask& mask, svg::Vec2 p);

}  // namespace aniclipart::rig
