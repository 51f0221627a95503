// Rigging an input file as the CLI commands take it: an SVG (normalized onto the square canvas, then
// rig_scene) or a PNG with alpha (rig_bitmap), with optional given keypoints (AniClipart keypoint SVG
// or COCO pose JSON), skeleton and layer files. Canvas pixels.
#pragma once

#include <optional>
#include <string>

#include "aniclipart/rig/rig.h"
#include "aniclipart/svg/scene.h"

namespace aniclipart::rig {

/// The files and settings of `aniclipart rig` (and of animate's rigging options).
struct RigInputOptions {
  std::string keypoints;   ///< *_keypoint.svg (in the input's own frame), or empty (automatic)
  std::string pose;        ///< 17-point COCO pose JSON (input pixels), or empty
  std::string skeleton;    ///< *_skeleton.txt (needs keypoints or pose), or empty
  std::string layers;      ///< *_layer.json, "auto" (top-level groups), or empty; SVG only
  double rho = 0.75, min_angle = 20, max_area = 30;
  RigTemplate rig_template = RigTemplate::Auto;  ///< automatic keypoints: person template auto|human|none
  double canvas = 256;     ///< the square canvas size (px)
  bool subdivide = false;  ///< split path segments at mesh edges (SVG only; ignored for a PNG)
  /// Keypoints (with bones and names) already in canvas pixels, e.g. edited by hand in the studio; when
  /// set they are used as given (Rig::rig_template "given") and the keypoint/pose/skeleton files are ignored.
  std::optional<KeypointInput> canvas_keypoints;
};

/// A rigged input and the scene it was rigged from.
struct RiggedInput {
  Rig rig;
  svg::Scene scene;       ///< the normalized scene (SVG inputs; empty for a PNG)
  std::string scene_svg;  ///< svg::write_svg(scene) (SVG inputs; empty for a PNG)
  int image_width = 0, image_height = 0;  ///< PNG inputs: the image size
};

/// True when `path` is a PNG: by its magic bytes, or by its extension when it cannot be read.
bool is_png_input(const std::string& path);

/// Rigs `input` (SVG or PNG). Throws input_error naming the file for unreadable or unusable inputs,
/// usage_error for inconsistent options (a skeleton without keypoints; layers for a PNG).
RiggedInput rig_input_file(const std::string& input, const RigInputOptions& options);

}  // namespace aniclipart::rig
