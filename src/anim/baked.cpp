// baked: anim.json → per-pose keypoints, meshes and points → frame scenes and frames, on plain arrays.
#include "aniclipart/anim/baked.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "aniclipart/core/error.h"
#include "aniclipart/deform/deform_cpu.h"
#include "aniclipart/deform/scene_points.h"
#include "aniclipart/motion/bezier_points.h"
#include "aniclipart/raster/render_rgba.h"
#include "aniclipart/raster/warp_texture_rgba.h"
#include "aniclipart/rig/rig_json.h"

namespace aniclipart::anim {
namespace {

// Rows of a [rows, n, 2] trajectory as point lists.
std::vector<PointList> trajectory_rows(const Trajectory& t) {
  std::vector<PointList> out(static_cast<size_t>(t.size(0)));
  for (int64_t i = 0; i < t.size(0); ++i)
    for (int64_t j = 0; j < t.size(1); ++j) out[i].push_back({t.at(i, j, 0), t.at(i, j, 1)});
  return out;
}

// One layer's mesh solver (ARAP or LBS) and the global keypoint of each of its handles.
struct LayerSolver {
  std::optional<deform::ArapCpu> arap;
  std::optional<deform::LbsCpu> lbs;
  std::vector<int64_t> keypoints;
  PointList solve(const PointList& targets) const { return arap ? arap->solve(targets) : lbs->solve(targets); }
};

LayerSolver layer_solver(const rig::Rig& r, size_t l, DeformMethod method, double handle_weight,
                         const std::string& file) {
  const rig::RigLayer& layer = r.layers[l];
  const LayerHandles handles = layer_handles(r, l, file);
  LayerSolver s;
  s.keypoints = handles.keypoints;
  try {
    if (method == DeformMethod::Lbs)
      s.lbs.emplace(layer.mesh.vertices, layer.mesh.triangles, handles.vertices);
    else
      s.arap.emplace(layer.mesh.vertices, layer.mesh.triangles, handles.vertices, handle_weight);
  } catch (const Error& e) {
    if (e.kind() != ErrorKind::Usage) throw;
    throw input_error(file, str_cat("layer ", l, " (", layer.name, "): ", e.what()));
  }
  return s;
}

// The bound points of one pose in scene order, from its deformed layer meshes (bindings checked).
PointList bound_points(const rig::Rig& r, const std::vector<int64_t>& scene_order,
                       const std::vector<const PointList*>& layer_vertices) {
  PointList rig_order(r.bindings.size());
  for (size_t i = 0; i < r.bindings.size(); ++i) {
    const rig::PointBinding& b = r.bindings[i];
    const auto& tri = r.layers[b.layer].mesh.triangles[b.triangle];
    const PointList& v = *layer_vertices[b.layer];
    double x = 0, y = 0;
    for (int c = 0; c < 3; ++c) x += b.weights[c] * v[tri[c]].x, y += b.weights[c] * v[tri[c]].y;
    rig_order[i] = {x, y};
  }
  PointList out;
  out.reserve(scene_order.size());
  for (const int64_t i : scene_order) out.push_back(rig_order.at(static_cast<size_t>(i)));
  return out;
}

imageio::ImageRgba8 straight_image(const raster::RgbaImage& premultiplied) {
  imageio::ImageRgba8 img;
  img.width = premultiplied.width, img.height = premultiplied.height;
  img.pixels = raster::to_straight_rgba8(premultiplied);
  return img;
}

// One scene per unique pose (the bound scene with the pose's points).
std::vector<svg::Scene> pose_scenes(const BakedAnimation& b) {
  if (rig::is_bitmap_rig(b.rigged.rig))
    throw usage_error("this animation is of a bitmap (PNG) clipart: it has no vector paths (vector outputs such as "
                      "SVG, Lottie and the HTML preview need an SVG input)");
  const int64_t np = deform::scene_point_count(b.rigged.scene);
  std::vector<svg::Scene> poses;
  poses.reserve(b.points_per_pose.size());
  for (const PointList& pts : b.points_per_pose) {
    ANICLIPART_CHECK(static_cast<int64_t>(pts.size()) == np, "a pose has ", pts.size(), " points but the scene has ", np);
    std::vector<double> flat;
    flat.reserve(2 * pts.size());
    for (const auto& p : pts) flat.push_back(p.x), flat.push_back(p.y);
    poses.push_back(deform::warp_scene_frame(b.rigged.scene, flat.data()));
  }
  return poses;
}

// Bitmap rigs: the image carried through the deformed mesh at the scale that fits width × height,
// centred, then the background.
std::vector<imageio::ImageRgba8> render_bitmap_frames(const BakedAnimation& b, int width, int height,
                                                      const std::optional<svg::Rgba>& background) {
  const rig::Rig& r = b.rigged.rig;
  ANICLIPART_CHECK(r.layers.size() == 1, "a bitmap rig has one layer, this one has ", r.layers.size());
  const imageio::ImageRgba8& img = r.bitmap.image;
  ANICLIPART_CHECK(img.width > 0 && img.height > 0 &&
                       img.pixels.size() == static_cast<size_t>(img.width) * img.height * 4,
                   "the bitmap rig has no image");
  const double scale = std::min(width / r.width, height / r.height);
  raster::WarpTextureOptions o;
  o.width = static_cast<int>(std::lround(r.width * scale));
  o.height = static_cast<int>(std::lround(r.height * scale));
  o.output_scale = scale;
  o.texture_scale = r.bitmap.texture_scale;
  o.texture_offset_x = r.bitmap.texture_offset_x;
  o.texture_offset_y = r.bitmap.texture_offset_y;
  const rig::Mesh& mesh = r.layers[0].mesh;
  std::vector<double> rest;
  for (const auto& p : mesh.vertices) rest.push_back(p.x), rest.push_back(p.y);
  std::vector<int64_t> faces;
  for (const auto& t : mesh.triangles) faces.insert(faces.end(), {t[0], t[1], t[2]});
  std::vector<std::vector<double>> poses;
  for (const PointList& v : b.layer_vertices_per_pose.at(0)) {
    poses.emplace_back();
    for (const auto& p : v) poses.back().push_back(p.x), poses.back().push_back(p.y);
  }
  const std::vector<raster::RgbaImage> warped =
      raster::warp_texture_frames(raster::premultiplied_texture(img.pixels.data(), img.width, img.height), rest,
                                  faces, poses, o);
  float bg[4] = {0, 0, 0, 0};
  if (background) {
    const svg::Rgba c = *background;
    bg[0] = c.r * c.a, bg[1] = c.g * c.a, bg[2] = c.b * c.a, bg[3] = c.a;
  }
  const int pad_x = width - o.width, pad_y = height - o.height;
  const int x0 = std::max(0, pad_x / 2), y0 = std::max(0, pad_y / 2);
  const int cw = std::min(width, o.width), ch = std::min(height, o.height);
  std::vector<imageio::ImageRgba8> per_pose;
  for (const raster::RgbaImage& w : warped) {
    raster::RgbaImage canvas;
    canvas.width = width, canvas.height = height;
    canvas.pixels.assign(static_cast<size_t>(width) * height * 4, 0.f);
    for (int y = 0; y < ch; ++y)
      std::copy_n(w.pixels.begin() + static_cast<size_t>(y) * o.width * 4, static_cast<size_t>(cw) * 4,
                  canvas.pixels.begin() + (static_cast<size_t>(y + y0) * width + x0) * 4);
    if (background)
      for (size_t i = 0; i < canvas.pixels.size(); i += 4) {
        const float keep = 1 - canvas.pixels[i + 3];
        for (int c = 0; c < 4; ++c) canvas.pixels[i + c] += bg[c] * keep;
      }
    per_pose.push_back(straight_image(canvas));
  }
  return motion::expand_to_frames(per_pose, b.schedule);
}

}  // namespace

motion::LoopSchedule animation_schedule(const Animation& anim) {
  return motion::loop_schedule(anim.frames, anim.kind == TrajectoryKind::Frames ? 0 : anim.loop_count);
}

std::vector<PointList> keypoints_per_pose(const Animation& anim, const rig::Rig& rig) {
  switch (anim.kind) {
    case TrajectoryKind::Bezier: {
      const Trajectory& t = anim.trajectory;
      std::vector<double> control = t.values;
      const int64_t curves = t.size(0), order = t.size(1) - 1;
      ANICLIPART_CHECK(curves == static_cast<int64_t>(rig.keypoints.size()), "the trajectories have ", curves,
                       " curves but the rig has ", rig.keypoints.size(), " keypoints");
      if (anim.pin_start)
        for (int64_t k = 0; k < curves; ++k)
          control[k * (order + 1) * 2] = rig.keypoints[k].x, control[k * (order + 1) * 2 + 1] = rig.keypoints[k].y;
      const std::vector<double> v =
          motion::sample_bezier_points(control, curves, order, animation_schedule(anim).pose_times);
      std::vector<PointList> out(v.size() / std::max<size_t>(1, 2 * curves));
      for (size_t q = 0; q < out.size(); ++q)
        for (int64_t k = 0; k < curves; ++k) out[q].push_back({v[(q * curves + k) * 2], v[(q * curves + k) * 2 + 1]});
      return out;
    }
    case TrajectoryKind::Poses:
    case TrajectoryKind::Frames: return trajectory_rows(anim.trajectory);
    case TrajectoryKind::Points: break;
  }
  throw usage_error("keypoints_per_pose: an animation of kind \"points\" has no keypoint trajectories");
}

BakedAnimation bake(const Animation& anim, const std::string& file) {
  validate_animation(anim, file);
  const std::string rig_file = file + " (rig)";
  BakedAnimation b;
  b.anim = anim;
  b.rigged = rigged_from_json(anim.rig_json, rig_file);
  b.schedule = animation_schedule(anim);
  if (anim.kind == TrajectoryKind::Points) {
    b.points_per_pose = trajectory_rows(anim.trajectory);
    return b;
  }
  const rig::Rig& r = b.rigged.rig;
  if (r.layers.empty()) throw input_error(rig_file, "the rig has no layers");
  if (anim.deformation == DeformMethod::None) throw usage_error("deformation \"none\" has no mesh to precompute");
  b.keypoints_per_pose = keypoints_per_pose(anim, r);
  const size_t poses = b.keypoints_per_pose.size();
  b.layer_vertices_per_pose.resize(r.layers.size());
  for (size_t l = 0; l < r.layers.size(); ++l) {
    const LayerSolver s = layer_solver(r, l, anim.deformation, anim.handle_weight, rig_file);
    for (size_t q = 0; q < poses; ++q) {
      PointList targets;
      for (const int64_t k : s.keypoints) targets.push_back(b.keypoints_per_pose[q][k]);
      b.layer_vertices_per_pose[l].push_back(s.solve(targets));
    }
  }
  check_bindings(r, rig_file);
  for (size_t q = 0; q < poses; ++q) {
    std::vector<const PointList*> layers;
    for (const auto& lv : b.layer_vertices_per_pose) layers.push_back(&lv[q]);
    b.points_per_pose.push_back(bound_points(r, b.rigged.scene_order, layers));
  }
  return b;
}

std::vector<svg::Scene> frame_scenes(const BakedAnimation& b) {
  return motion::expand_to_frames(pose_scenes(b), b.schedule);
}

std::vector<imageio::ImageRgba8> render_frames(const BakedAnimation& b, int width, int height,
                                               const std::optional<svg::Rgba>& background) {
  if (width <= 0 || height <= 0) throw usage_error(str_cat("frame size must be positive, got ", width, "x", height));
  if (rig::is_bitmap_rig(b.rigged.rig)) return render_bitmap_frames(b, width, height, background);
  std::vector<imageio::ImageRgba8> per_pose;
  for (const auto& scene : pose_scenes(b)) {
    raster::RenderOptions o = raster::fit_options(scene, width, height);
    if (background) o.background = *background;
    per_pose.push_back(straight_image(raster::render_scene_rgba(scene, o)));
  }
  return motion::expand_to_frames(per_pose, b.schedule);
}

}  // namespace aniclipart::anim
