// Animated SVG (SMIL) and per-frame static SVGs of a VectorAnimation.
#pragma once

#include <string>

#include "aniclipart/vector_anim/vector_animation.h"

namespace aniclipart::vector_anim {

/// How values between frames are shown.
enum class Interpolation {
  Hold,    ///< each frame shown unchanged for 1/fps s (SMIL calcMode="discrete", Lottie h:1): exactly our frames
  Linear,  ///< frames interpolated linearly, the last one back into the first (calcMode="linear")
};

struct AnimatedSvgOptions {
  Interpolation interpolation = Interpolation::Hold;
  /// Coordinates rounded to this many decimals (canvas pixels); < 0 keeps every digit (exact).
  int decimals = 2;
  /// Prefix for the gradient ids, so that several outputs can be inlined in one HTML page.
  std::string id_prefix;
};

/// A standalone SVG document that plays `animation` in a loop: the structure, paints, groups and
/// opacities of svg::write_svg(frames[0]), plus per path one
/// <animate attributeName="d" values="d0;…" keyTimes="…" dur="{F/fps}s" repeatCount="indefinite">
/// (Hold: F values at keyTimes f/F, calcMode="discrete"; Linear: F+1 values ending on d0 at
/// keyTimes f/F and 1, calcMode="linear"). A gradient whose geometry changes gets its own copy per
/// path paint with animated gradient-space attributes and its gradientTransform animated as
/// translate · rotate · skewX · scale (additive <animateTransform>s), which equals each frame's
/// Gradient::to_canvas exactly at the frame times. Background (if set): a full-canvas <rect>.
/// Throws Error(Usage) when validate_animation fails or a gradient transform is singular.
std::string animated_svg(const VectorAnimation& animation, const AnimatedSvgOptions& options = {});

/// animated_svg written atomically to `path`. Throws Error(BadInput) naming `path` if unwritable.
void write_animated_svg(const std::string& path, const VectorAnimation& animation,
                        const AnimatedSvgOptions& options = {});

/// Writes each frame as a static SVG (svg::write_svg, plus the background rect if set) to
/// `dir`/frame_0000.svg, frame_0001.svg, …, creating `dir` if needed; each file atomically.
/// Returns the paths written, in frame order. Throws Error(BadInput) naming the path that failed.
std::vector<std::string> write_frame_svgs(const std::string& dir, const VectorAnimation& animation);

}  // namespace aniclipart::vector_anim
