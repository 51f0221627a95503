// playback: anim.json → per-frame keypoints, meshes, scenes and rendered frames.
#include "aniclipart/anim/playback.h"

#include <ATen/ATen.h>

#include "aniclipart/core/error.h"
#include "aniclipart/deform/warp_scene.h"
#include "aniclipart/motion/bezier.h"
#include "aniclipart/raster/render.h"
#include "aniclipart/rig/bitmap.h"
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

namespace {

imageio::ImageRgba8 to_image(const at::Tensor& premultiplied) {
  const at::Tensor rgba = raster::to_straight_rgba8(premultiplied).contiguous();
  imageio::ImageRgba8 img;
  img.width = static_cast<int>(rgba.size(1)), img.height = static_cast<int>(rgba.size(0));
  const auto* px = rgba.data_ptr<uint8_t>();
  img.pixels.assign(px, px + rgba.numel());
  return img;
}

// Bitmap rigs: the image carried through the deformed mesh (rig::render_bitmap_frames), scaled
// uniformly to fit width × height and centred, then the background.
std::vector<imageio::ImageRgba8> render_bitmap_frames(const Playback& p, int width, int height,
                                                      const std::optional<svg::Rgba>& background) {
  const rig::Rig& r = p.rigged.rig;
  const double scale = std::min(width / r.width, height / r.height);
  at::Tensor frames = rig::render_bitmap_frames(r, p.pose_layer_vertices.at(0).to(at::kFloat), scale);  // [Q, h, w, 4]
  const int64_t pad_x = width - frames.size(2), pad_y = height - frames.size(1);
  if (pad_x != 0 || pad_y != 0) {
    at::Tensor canvas = at::zeros({frames.size(0), height, width, 4}, frames.options());
    const int64_t w = std::min<int64_t>(width, frames.size(2)), h = std::min<int64_t>(height, frames.size(1));
    canvas.narrow(1, std::max<int64_t>(0, pad_y / 2), h).narrow(2, std::max<int64_t>(0, pad_x / 2), w)
        .copy_(frames.narrow(1, 0, h).narrow(2, 0, w));
    frames = canvas;
  }
  if (background) {
    const svg::Rgba c = *background;
    const at::Tensor bg = at::tensor({c.r * c.a, c.g * c.a, c.b * c.a, c.a}, at::kFloat);
    frames = frames + bg * (1 - frames.narrow(3, 3, 1));
  }
  std::vector<imageio::ImageRgba8> rendered;
  for (int64_t q = 0; q < frames.size(0); ++q) rendered.push_back(to_image(frames[q]));
  std::vector<imageio::ImageRgba8> out;
  for (const int64_t q : p.schedule.frame_pose) out.push_back(rendered.at(static_cast<size_t>(q)));
  return out;
}

}  // namespace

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
  if (rig::is_bitmap_rig(p.rigged.rig))
    throw usage_error("this animation is of a bitmap (PNG) clipart: it has no vector paths (vector outputs such as "
                      "SVG, Lottie and the HTML preview need an SVG input)");
  const std::vector<svg::Scene> poses = deform::warp_scene(p.rigged.scene, p.pose_points);
  std::vector<svg::Scene> out;
  out.reserve(p.schedule.frame_pose.size());
  for (const int64_t q : p.schedule.frame_pose) out.push_back(poses.at(static_cast<size_t>(q)));
  return out;
}

std::vector<imageio::ImageRgba8> render_frames(const Playback& p, int width, int height,
                                               const std::optional<svg::Rgba>& background) {
  if (width <= 0 || height <= 0) throw usage_error(str_cat("frame size must be positive, got ", width, "x", height));
  if (rig::is_bitmap_rig(p.rigged.rig)) return render_bitmap_frames(p, width, height, background);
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
