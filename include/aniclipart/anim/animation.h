// The animation file (anim.json, format "aniclipart-animation", docs/animation-format.md): everything
// needed to play an animation back without a model — the rig (embedded rig.json document), the
// trajectories (Bézier control points, or per-pose / per-frame keypoints, or per-pose path points for
// the deformation-free baseline), frame count, fps, loop schedule, canvas, background, and the
// settings that produced it. Canvas pixels, x right, y down. Plain C++ (no LibTorch).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "aniclipart/svg/scene.h"

namespace aniclipart::anim {

/// How the rig's mesh follows the keypoints: ARAP, the LBS baseline, or none (path points stored).
enum class DeformMethod { Arap, Lbs, None };

/// "arap", "lbs", "none" ↔ DeformMethod. parse throws usage_error naming `what` for other names.
DeformMethod parse_deform_method(const std::string& name, const std::string& what = "deformation");
std::string deform_method_name(DeformMethod method);

/// A float64 array of rank 3, row-major: the trajectories as stored (anim/animation_tensors.h
/// converts to and from tensors).
struct Trajectory {
  std::array<int64_t, 3> shape{0, 0, 0};
  std::vector<double> values;  ///< shape[0] · shape[1] · shape[2] values
  bool empty() const { return values.empty(); }
  int64_t size(int dim) const { return shape.at(static_cast<size_t>(dim)); }
  /// The value at (i, j, k) (unchecked).
  double at(int64_t i, int64_t j, int64_t k) const { return values[static_cast<size_t>((i * shape[1] + j) * shape[2] + k)]; }
};

/// What `Animation::trajectory` holds.
enum class TrajectoryKind {
  Bezier,  ///< #K by n+1 by 2 Bézier control points per keypoint, sampled at the schedule's pose times
  Poses,   ///< #Q by #K by 2 keypoints per unique pose (Q = the loop schedule's pose count)
  Frames,  ///< #N by #K by 2 keypoints per video frame (no schedule: frame f shows row f)
  Points,  ///< #Q by #P by 2 bound-scene path points per unique pose (deformation "none")
};

std::string trajectory_kind_name(TrajectoryKind kind);

struct Animation {
  double width = 256, height = 256;          ///< canvas size (the rig's)
  int64_t frames = 24;                       ///< N video frames
  double fps = 8;                            ///< playback rate
  int64_t loop_count = 2;                    ///< ping-pong loops (motion/loop_schedule.h); ignored for Frames
  std::optional<svg::Rgba> background = svg::Rgba{1, 1, 1, 1};  ///< nullopt: transparent
  DeformMethod deformation = DeformMethod::Arap;
  double handle_weight = 3000;               ///< ARAP soft handle weight
  TrajectoryKind kind = TrajectoryKind::Bezier;
  Trajectory trajectory;                     ///< shape per `kind`
  bool pin_start = true;                     ///< Bezier: the curves start at the rest keypoints
  std::string rig_json;                      ///< the embedded rig document (format "aniclipart-rig")
  std::string settings_json = "{}";          ///< a JSON object: the settings that produced the animation
};

/// Checks the animation's internal consistency (shapes against the embedded rig, frame counts,
/// schedule). Throws input_error(file, …) naming the first problem.
void validate_animation(const Animation& anim, const std::string& file = "");

/// anim.json text (pretty-printed; "trajectories" is a top-level key).
std::string animation_to_json(const Animation& anim);

/// Parses anim.json. Throws input_error(file, …) for malformed documents, with the field named.
Animation animation_from_json(const std::string& text, const std::string& file = "");

/// Reads / writes anim.json (the write is atomic).
Animation read_animation(const std::string& path);
void write_animation(const std::string& path, const Animation& anim);

}  // namespace aniclipart::anim
