// vector_anim::VectorAnimation — a looping vector animation: frames of one clipart with the same
// path structure, the input of every editable vector output (animated SVG, Lottie, HTML preview).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "aniclipart/svg/scene.h"

namespace aniclipart::vector_anim {

/// #F frames (F ≥ 1) of one clipart, played in a loop at `fps` frames per second.
/// Every frame has the same structure as frames[0]: the same paths, contours and point counts,
/// paint kinds, stops, styles, opacities and groups. Only the contour points (canvas pixels) and
/// the gradient geometry (Gradient::to_canvas and the gradient-space points) change from frame to
/// frame; everything else is taken from frames[0].
struct VectorAnimation {
  std::vector<svg::Scene> frames;
  double fps = 8;                       ///< frames per second, > 0
  std::optional<svg::Rgba> background;  ///< painted under every frame; nullopt: transparent
};

/// Checks the contract above: at least one frame, fps finite and > 0, a positive canvas size equal
/// in every frame, and the same path, contour and point counts, closed flags and paint kinds
/// (gradient type, stop count) in every frame. Throws Error(Usage) naming the first mismatch
/// ("frame 3, path 7 (id "arm"), contour 0: 13 points, frame 0 has 16").
void validate_animation(const VectorAnimation& animation);

/// Duration of one loop in seconds: frames.size() / fps.
double duration_seconds(const VectorAnimation& animation);

}  // namespace aniclipart::vector_anim
