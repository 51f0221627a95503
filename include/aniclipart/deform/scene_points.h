// A scene with its path points replaced, on plain arrays (float64, no LibTorch); deform/warp_scene.h
// is the batched tensor front. Canvas pixels, x right, y down.
#pragma once

#include <cstdint>
#include <vector>

#include "aniclipart/svg/scene.h"

namespace aniclipart::deform {

/// Number of path points of the scene in binding order (all points of all contours of all paths).
int64_t scene_point_count(const svg::Scene& scene);

/// A copy of `scene` whose path points are `points` (#P by 2 values, scene order: paths, contours,
/// points; #P = scene_point_count(scene)). Gradient paints follow their path by the least-squares
/// similarity of its rest points onto its new points, picture paints by the least-squares affine
/// map (see warp_scene).
svg::Scene warp_scene_frame(const svg::Scene& scene, const double* points);

}  // namespace aniclipart::deform
