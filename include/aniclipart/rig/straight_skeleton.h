// Template-free keypoint graph: the interior straight skeleton of an outline (CGAL), keeping only
// the inner bisectors (those touching no contour vertex), as AniClipart's keypoint_detection does.
#pragma once

#include "aniclipart/rig/outline.h"

namespace aniclipart::rig {

/// Interior straight skeleton of `poly` (outer CCW, holes CW, simple rings, canvas pixels).
/// Returns the skeleton vertices joined by inner bisectors, nodes renumbered 0..N−1 in ascending
/// CGAL vertex id, edges sorted. Deterministic. Holes that make the skeleton construction fail are
/// dropped one by one; returns an empty graph when even the outer ring alone fails or is not simple.
SkeletonGraph interior_skeleton(const OutlinePolygon& poly);

}  // namespace aniclipart::rig
