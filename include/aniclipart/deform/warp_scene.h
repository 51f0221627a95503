// Writes warped path points back into copies of an svg::Scene, one per frame.
#pragma once

#include <ATen/core/Tensor.h>

#include <vector>

#include "aniclipart/deform/scene_points.h"
#include "aniclipart/svg/scene.h"

namespace aniclipart::deform {

/// For each frame f, a copy of `scene` whose path points are points[f] (in scene order: paths,
/// contours, points), canvas pixels. Gradient paints move with their path: each gradient's
/// to_canvas is composed with the least-squares similarity (rotation, uniform scale, translation)
/// of the path's rest points onto its warped points; picture paints (SVG <image>) with the
/// least-squares affine map (so a picture stretches and shears with its rectangle, exactly when
/// the mesh moves the rectangle affinely); everything else is unchanged.
///  points: #Fr by #P by 2 floating, #P = scene_point_count(scene), any device.
/// Throws aniclipart::Error(Usage) if the shape does not match.
std::vector<svg::Scene> warp_scene(const svg::Scene& scene, const at::Tensor& points);

}  // namespace aniclipart::deform
