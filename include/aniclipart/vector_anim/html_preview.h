// A self-contained HTML preview page of a VectorAnimation with the rig overlaid.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "aniclipart/vector_anim/vector_animation.h"

namespace aniclipart::vector_anim {

/// What the preview can draw over the animation (all in canvas pixels; any member may be empty).
struct PreviewOverlay {
  std::vector<std::vector<svg::Vec2>> keypoints_per_frame;  ///< #F by #K keypoints
  std::vector<std::array<int, 2>> bones;                    ///< keypoint index pairs
  std::vector<std::vector<std::array<int, 3>>> layer_triangles;             ///< #L layers by #T triangles (vertex indices)
  std::vector<std::vector<std::vector<svg::Vec2>>> layer_vertices_per_frame;  ///< #L by #F by #V mesh vertices
  std::vector<std::vector<svg::Vec2>> trajectories;         ///< polylines (e.g. #K by #F keypoint paths)
};

/// The page: the animated SVG inline (gradient ids prefixed) driven by script frame by frame,
/// an overlay SVG with per-frame mesh triangles, keypoints, bones and the trajectories, toggles
/// for each overlay, play/pause, a scrub slider, a frame counter and an fps field. No external
/// resources: no scripts, styles, fonts or images are fetched. Throws Error(Usage) when
/// validate_animation fails or the overlay does not match the animation (keypoints or mesh
/// vertices given for a different frame count, indices out of range).
std::string html_preview(const VectorAnimation& animation, const PreviewOverlay& overlay = {});

/// html_preview written atomically to `path`. Throws Error(BadInput) naming `path` if unwritable.
void write_html_preview(const std::string& path, const VectorAnimation& animation,
                        const PreviewOverlay& overlay = {});

}  // namespace aniclipart::vector_anim
