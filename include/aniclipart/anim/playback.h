// Playback with tensors: an animation baked (anim/baked.h: keypoints, meshes and points per unique
// pose, scenes and frames per video frame) plus the same values as float64 tensors, for the
// evaluation metrics, the Python module and tests. Canvas pixels.
#pragma once

#include <ATen/core/Tensor.h>

#include <vector>

#include "aniclipart/anim/animation.h"
#include "aniclipart/anim/animation_tensors.h"
#include "aniclipart/anim/baked.h"
#include "aniclipart/motion/schedule_tensors.h"

namespace aniclipart::anim {

/// A baked animation and its per-pose values as tensors. frame_scenes, render_frames and
/// export_animation take it as the BakedAnimation it is.
struct Playback : BakedAnimation {
  at::Tensor pose_keypoints;                    ///< #Q by #K by 2 float64 (undefined for TrajectoryKind::Points)
  at::Tensor pose_points;                       ///< #Q by #P by 2 float64 bound-scene points per pose
  std::vector<at::Tensor> pose_layer_vertices;  ///< per layer #Q by #V_l by 2 (empty for Points)
};

/// Keypoints at the schedule's unique poses as a #Q by #K by 2 float64 tensor (keypoints_per_pose).
/// Throws for TrajectoryKind::Points.
at::Tensor pose_keypoints(const Animation& anim);

/// Evaluates the animation (bake; validates it first; errors name `file`).
Playback play(const Animation& anim, const std::string& file = "");

/// Keypoints of every video frame: #N by #K by 2 float64 (undefined for TrajectoryKind::Points).
at::Tensor frame_keypoints(const Playback& p);

}  // namespace aniclipart::anim
