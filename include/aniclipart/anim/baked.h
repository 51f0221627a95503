// An animation baked for playback without LibTorch: anim.json evaluated in float64 on the CPU —
// Bézier sampling, ARAP or LBS with Eigen (deform/deform_cpu.h), the barycentric warp — into the
// keypoints, meshes and path points of each unique pose, then one scene and one rendered frame per
// video frame. What export uses (the `aniclipart export` binary has no LibTorch); anim/playback.h
// adds tensors on top. The deformation solves the equations of the differentiable deformer
// (anim/deformer.h), so both agree to rounding. Canvas pixels, x right, y down.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "aniclipart/anim/animation.h"
#include "aniclipart/anim/rigged.h"
#include "aniclipart/imageio/png.h"
#include "aniclipart/motion/loop_schedule.h"
#include "aniclipart/svg/scene.h"

namespace aniclipart::anim {

using PointList = std::vector<svg::Vec2>;

struct BakedAnimation {
  Animation anim;
  RiggedClipart rigged;
  motion::LoopSchedule schedule;                        ///< frame → pose (identity with Q = N for Frames)
  std::vector<PointList> keypoints_per_pose;            ///< #Q lists of #K (empty for TrajectoryKind::Points)
  std::vector<PointList> points_per_pose;               ///< #Q lists of #P bound-scene points, scene order
  std::vector<std::vector<PointList>> layer_vertices_per_pose;  ///< per layer, #Q lists of #V_l (empty for Points)
};

/// The loop schedule an animation uses (identity for TrajectoryKind::Frames).
motion::LoopSchedule animation_schedule(const Animation& anim);

/// Keypoints at the schedule's unique poses: #Q lists of #K (Bézier curves sampled at the pose
/// times, their first control point pinned to `rig`'s rest keypoints when anim.pin_start; Poses and
/// Frames as stored). Throws usage_error for TrajectoryKind::Points.
std::vector<PointList> keypoints_per_pose(const Animation& anim, const rig::Rig& rig);

/// Validates and evaluates the animation. Errors name `file` (the rig's as "file (rig)").
BakedAnimation bake(const Animation& anim, const std::string& file = "");

/// One scene per video frame (N), the bound scene's structure with each pose's points
/// (deform::warp_scene_frame). Throws usage_error for a bitmap rig (it has no paths).
std::vector<svg::Scene> frame_scenes(const BakedAnimation& baked);

/// The N frames rendered at width × height (the canvas scaled to fit and centred) over
/// `background` (nullopt: transparent; pass baked.anim.background for the animation's own),
/// straight RGBA8: vector rigs by the plain renderer, bitmap rigs by the textured-mesh warp.
/// Unique poses are rendered once. Throws usage_error for a non-positive size.
std::vector<imageio::ImageRgba8> render_frames(const BakedAnimation& baked, int width, int height,
                                               const std::optional<svg::Rgba>& background);

}  // namespace aniclipart::anim
