// A picture of the rig for people: the clipart, each layer's mesh, the bones and numbered keypoints.
#pragma once

#include "aniclipart/imageio/png.h"
#include "aniclipart/rig/rig.h"
#include "aniclipart/svg/scene.h"

namespace aniclipart::rig {

/// Renders `scene` on white at `scale` × the canvas, then draws every layer's mesh edges (one colour
/// per layer), the bones (red) and the keypoints (dots) with their index in a built-in bitmap font
/// and, for named keypoints (Rig::keypoint_names), their name beside it.
/// Returns an image of round(width·scale) × round(height·scale) pixels.
imageio::ImageRgba8 render_rig_overlay(const svg::Scene& scene, const Rig& rig, double scale = 2);

}  // namespace aniclipart::rig
