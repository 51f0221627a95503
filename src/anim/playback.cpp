// playback: anim.json → per-frame keypoints, meshes, scenes and rendered frames.
#include "aniclipart/anim/playback.h"

#include <ATen/ATen.h>

#include "aniclipart/core/error.h"
#include "aniclipart/deform/warp_scene.h"
#include "aniclipart/motion/bezier.h"
#include "aniclipart/raster/render.h"
#include "aniclipart/rig/rig_json.h"

namespace aniclipart::anim {

motion::LoopSchedule animation_schedule(const Animation& anim) {
  if (anim.kind != TrajectoryKind::Frames) return motion::loop_schedule(anim.frames, anim.loop_count);
  motion::LoopSchedule s = motion::loop_schedule(anim.frames, 0);
  return s;
}

at::Tensor pose_keypoints(const Animation& anim) {
  switch (anim.kind) {
    case TrajectoryKind::Bezier: {
      const motion::LoopSchedule s = animation_schedule(anim);
      at::Tensor control = anim.trajectory.to(at::kDouble).clone();
      if (anim.pin_start) {
        const rig::Rig r = rig::rig_from_json(anim.rig_json, "");
        control.select(1, 0).copy_(rest_keypoints(r));
      }
      return motion::sample_bezier(control, motion::pose_times_tensor(s, control.options()));
    }
    case TrajectoryKind::Poses:
    case TrajectoryKind::Frames: return anim.trajectory.to(at::kDouble);
    case TrajectoryKind::Points: break;
  }
  throw usage_error("pose_keypoints: an animation of kind \"points\" has no keypoint trajectories");
}

Playback play(const Animation& anim, const std::string& file) {
  validate_animation(anim, file);
  Playback p;
  p.anim = anim;
  p.rigged = rigged_from_json(anim.rig_json, file + " (rig)");
  p.schedule = animation_schedule(anim);
  if (anim.kind == TrajectoryKind::Points) {
    p.pose_points = anim.trajectory.to(at::kDouble);
    return p;
  }
  p.pose_keypoints = pose_keypoints(anim);
  const Deformer d = make_deformer(p.rigged, anim.deformation, anim.handle_weight, file + " (rig)");
  at::NoGradGuard no_grad;
  p.pose_layer_vertices = deform_layers(d, p.pose_keypoints);
  p.pose_points = layer_vertices_to_scene_points(d, p.pose_layer_vertices);
  return p;
}

at::Tensor frame_keypoints(const Playback& p) {
  if (!p.pose_keypoints.defined()) return {};
  return motion::expand_to_frames(p.pose_keypoints, p.schedule);
}

std::vector<svg::Scene> frame_scenes(const Playback& p) {
  const std::vector<svg::Scene> poses = deform::warp_scene(p.rigged.scene, p.pose_points);
  std::vector<svg::Scene> out;
  out.reserve(p.schedule.frame_pose.size());
  for (const int64_t q : p.schedule.frame_pose) out.push_back(poses.at(static_cast<size_t>(q)));
  return out;
}

std::vector<imageio::ImageRgba8> render_frames(const Playback& p, int width, int height,
                                               const std::optional<svg::Rgba>& background) {
  if (width <= 0 || height <= 0) throw usage_error(str_cat("frame size must be positive, got ", width, "x", height));
  const std::vector<svg::Scene> poses = deform::warp_scene(p.rigged.scene, p.pose_points);
  std::vector<imageio::ImageRgba8> rendered;
  rendered.reserve(poses.size());
  for (const auto& scene : poses) {
    raster::RenderOptions o = raster::fit_options(scene, width, height);
    if (background) o.background = *background;
    const at::Tensor rgba = raster::to_straight_rgba8(raster::render_scene(scene, o)).contiguous();
    imageio::ImageRgba8 img;
    img.width = static_cast<int>(rgba.size(1)), img.height = static_cast<int>(rgba.size(0));
    const auto* px = rgba.data_ptr<uint8_t>();
    img.pixels.assign(px, px + rgba.numel());
    rendered.push_back(std::move(img));
  }
  std::vector<imageio::ImageRgba8> out;
  out.reserve(p.schedule.frame_pose.size());
  for (const int64_t q : p.schedule.frame_pose) out.push_back(rendered.at(static_cast<size_t>(q)));
  return out;
}

}  // namespace aniclipart::anim
