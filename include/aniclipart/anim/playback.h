// Playback of an animation file: trajectories → keypoints per frame → deformed meshes → one warped
// scene per video frame (and rendered frames). Canvas pixels.
#pragma once

#include <ATen/core/Tensor.h>

#include <vector>

#include "aniclipart/anim/animation.h"
#include "aniclipart/anim/rigged.h"
#include "aniclipart/imageio/png.h"
#include "aniclipart/motion/loop_schedule.h"
#include "aniclipart/svg/scene.h"

namespace aniclipart::anim {

/// Everything playback derives from an animation once.
struct Playback {
  Animation anim;
  RiggedClipart rigged;
  motion::LoopSchedule schedule;   ///< frame → pose (identity with Q = N for TrajectoryKind::Frames)
  at::Tensor pose_keypoints;       ///< #Q by #K by 2 float64 (undefined for TrajectoryKind::Points)
  at::Tensor pose_points;          ///< #Q by #P by 2 float64 bound-scene points per pose
  std::vector<at::Tensor> pose_layer_vertices;  ///< per layer #Q by #V_l by 2 (empty for Points)
};

/// The loop schedule an animation uses (identity for TrajectoryKind::Frames).
motion::LoopSchedule animation_schedule(const Animation& anim);

/// Keypoints at the schedule's unique poses: #Q by #K by 2 float64 (Bezier sampled at the pose
/// times with the pinned start applied; Poses / Frames as stored). Throws for TrajectoryKind::Points.
at::Tensor pose_keypoints(const Animation& anim);

/// Evaluates the animation (validates it first; errors name `file`).
Playback play(const Animation& anim, const std::string& file = "");

/// Keypoints of every video frame: #N by #K by 2 float64 (undefined for TrajectoryKind::Points).
at::Tensor frame_keypoints(const Playback& p);

/// One scene per video frame (N), same structure as the bound scene; gradients move with their paths
/// (deform::warp_scene).
std::vector<svg::Scene> frame_scenes(const Playback& p);

/// The N frames rendered at width × height (the canvas scaled to fit) over `background` (nullopt:
/// transparent; pass p.anim.background for the animation's own), straight RGBA8. Unique poses are
/// rendered once.
std::vector<imageio::ImageRgba8> render_frames(const Playback& p, int width, int height,
                                               const std::optional<svg::Rgba>& background);

}  // namespace aniclipart::anim
