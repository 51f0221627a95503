// Exporting a played-back animation to any output format: raster (GIF, MP4, WebP, PNG frames,
// sprite sheet) and editable vector (animated SVG, per-frame SVGs, Lottie, dotLottie, HTML preview).
// Plain C++ (no LibTorch).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "aniclipart/anim/baked.h"

namespace aniclipart::anim {

enum class ExportFormat { Gif, Mp4, Webp, PngSequence, SpriteSheet, AnimatedSvg, FrameSvgs, Lottie, DotLottie, Html };

/// The format's name as --format takes it: gif, mp4, webp, png, sprite, svg, svg-frames, lottie,
/// dotlottie, html.
std::string export_format_name(ExportFormat format);

/// Parses a --format name (also "json" for Lottie, ".lottie"). Throws usage_error listing the names.
ExportFormat parse_export_format(const std::string& name);

/// The format a path's extension implies: .gif .mp4 .webp .png (frame sequence) .svg (animated)
/// .json (Lottie) .lottie .html/.htm; a path ending in '/' or an existing folder: PNG frames.
/// Throws usage_error naming the path when the extension is unknown.
ExportFormat export_format_for_path(const std::string& path);

/// Whether the format needs the clipart as vectors (animated SVG, SVG frames, Lottie, HTML).
bool is_vector_format(ExportFormat format);

struct ExportOptions {
  std::optional<double> fps;              ///< default: the animation's
  int width = 0, height = 0;              ///< raster size; 0 = the canvas size (the other side keeps the aspect)
  bool override_background = false;      ///< true: use `background` instead of the animation's
  std::optional<svg::Rgba> background;    ///< nullopt with override: transparent
  bool webp_lossy = false;                ///< WebP: lossy VP8 (+alpha) instead of lossless
  float quality = 80;                     ///< WebP lossy quality 0–100
  int crf = 18;                           ///< MP4: x264 CRF
  bool gif_transparent = false;           ///< GIF: 1-bit transparency instead of compositing
  bool linear = false;                    ///< vector formats: interpolate between frames (default: hold each frame)
  bool overlay = true;                    ///< HTML: include the rig overlay (mesh, keypoints, bones, trajectories)
};

/// Writes the baked animation (or a Playback) to `path` in `format` (atomically: a failure or Ctrl-C leaves no partial
/// file). Returns the paths written (one, or one per frame for PNG / SVG frame sequences).
/// Throws usage_error for bad options, input_error(path, …) when the path cannot be written.
std::vector<std::string> export_animation(const BakedAnimation& playback, const std::string& path, ExportFormat format,
                                          const ExportOptions& options = {});

}  // namespace aniclipart::anim
