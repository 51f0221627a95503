// Scene normalization as AniClipart's offline preprocessing does it (svg_resize.py): uniform scale
// into a square canvas, duplicate-point and zero-length-segment removal, splitting of long segments.
#pragma once

#include "aniclipart/svg/scene.h"

namespace aniclipart::svg {

struct NormalizeOptions {
  double canvas_size = 256;         ///< N: the output canvas is N × N pixels
  double min_point_distance = 0.2;  ///< a segment whose end lies within this of the previous kept end is dropped, canvas px (after scaling)
  double max_segment_length = 5;    ///< segments longer than this are split, canvas px (after scaling); <= 0 disables
};

/// Returns `scene` normalized:
///  1. uniform scale s = N / max(W, H) about the canvas centre, the new centre at (N/2, N/2): the
///     W × H canvas becomes centred in N × N; gradients (to_canvas), stroke widths, dashes and
///     dash offsets are scaled too;
///  2. a closed contour whose last point differs from its first gets its closing line as an
///     explicit segment (svglib keeps the closing line; Contour::closed stays true);
///  3. per contour, a segment whose end point lies within min_point_distance of the previously
///     kept end point (initially the contour's start) is dropped, and the next kept segment starts
///     at that kept point (snapping); this also removes zero-length segments;
///  4. every segment is split into n = max(ceil(length / max_segment_length), 1) pieces of equal
///     parameter (de Casteljau; length = accurate arc length).
/// Contours left without segments are dropped unless closed one-point contours; paths left
/// without contours are dropped. Throws Error(Usage) when canvas_size <= 0 or the scene's size is
/// not positive.
Scene normalize(const Scene& scene, const NormalizeOptions& options = {});

}  // namespace aniclipart::svg
