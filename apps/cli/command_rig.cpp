// `aniclipart rig`: SVG → rig.json (keypoints, bones, meshes, bindings), optionally an overlay PNG;
// PNG (with alpha) → a bitmap rig.json (keypoints, bones, one mesh, the image itself).
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <string>

#include "aniclipart/core/atomic_file.h"
#include "aniclipart/core/error.h"
#include "aniclipart/imageio/png.h"
#include "aniclipart/rig/keypoint_files.h"
#include "aniclipart/rig/layers.h"
#include "aniclipart/rig/overlay.h"
#include "aniclipart/rig/rig.h"
#include "aniclipart/rig/rig_json.h"
#include "aniclipart/svg/normalize.h"
#include "aniclipart/svg/read_svg.h"
#include "aniclipart/svg/write_svg.h"
#include "commands.h"

namespace aniclipart::cli {

namespace {

struct RigArgs {
  std::string input, output, keypoints, pose, skeleton, layers, overlay, export_keypoints, export_skeleton, export_layers;
  double rho = 0.75, min_angle = 20, max_area = 30, canvas = 256, overlay_scale = 2;
  bool subdivide = false;
};

// A PNG input (by its magic bytes, or its extension when unreadable): rigged from its alpha channel.
bool is_png_input(const std::string& path) {
  if (imageio::is_png_file(path)) return true;
  const std::filesystem::path ext = std::filesystem::path(path).extension();
  std::string e = ext.string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return e == ".png";
}

void run_rig_png(const RigArgs& a) {
  // Options that only make sense for vector paths.
  const char* vector_only = !a.layers.empty()            ? "--layers"
                            : a.subdivide                 ? "--subdivide"
                            : !a.overlay.empty()          ? "--overlay"
                            : !a.export_layers.empty()    ? "--export-layers"
                                                          : nullptr;
  if (vector_only)
    throw input_error(a.input, str_cat(vector_only, " needs an SVG input; a PNG is rigged as one bitmap layer"));
  const imageio::ImageRgba8 image = imageio::read_png(a.input);
  rig::RigOptions o;
  o.rho = a.rho;
  o.min_angle = a.min_angle;
  o.max_area = a.max_area;
  o.bitmap_canvas = a.canvas;
  rig::KeypointInput given;
  bool have_given = false;
  if (!a.keypoints.empty()) {
    // Keypoint files in image pixels (or their own viewBox), mapped onto the canvas as the image is.
    const rig::KeypointFile kf = rig::read_keypoint_svg_file(a.keypoints);
    const double w = kf.view_width > 0 ? kf.view_width : image.width;
    const double h = kf.view_height > 0 ? kf.view_height : image.height;
    given.keypoints = rig::frame_to_canvas(kf.points, kf.view_x, kf.view_y, w, h, a.canvas);
    have_given = true;
  } else if (!a.pose.empty()) {
    const rig::Pose13 pose = rig::read_coco_pose_file(a.pose);
    given.keypoints = rig::frame_to_canvas(pose.points, 0, 0, image.width, image.height, a.canvas);
    given.bones = pose.bones;
    have_given = true;
  }
  if (!a.skeleton.empty()) {
    if (!have_given) throw usage_error("--skeleton needs --keypoints (automatic rigs make their own bones)");
    given.bones = rig::read_skeleton_file(a.skeleton, static_cast<int>(given.keypoints.size()));
  }
  const rig::Rig r = rig::rig_bitmap(image, o, have_given ? &given : nullptr, a.input);
  rig::write_rig_json(a.output, r);
  if (!a.export_keypoints.empty())
    core::write_file_atomic(a.export_keypoints, rig::keypoint_svg_string(r.keypoints, r.width, r.height));
  if (!a.export_skeleton.empty()) core::write_file_atomic(a.export_skeleton, rig::skeleton_string(r.bones));
  std::fprintf(stderr, "rig: bitmap %dx%d, %zu keypoints, %zu bones, %zu vertices, %zu triangles\n", image.width,
               image.height, r.keypoints.size(), r.bones.size(), r.layers[0].mesh.vertices.size(),
               r.layers[0].mesh.triangles.size());
  for (const auto& w : r.warnings) std::fprintf(stderr, "rig: warning: %s\n", w.c_str());
}

void run_rig(const RigArgs& a) {
  if (is_png_input(a.input)) return run_rig_png(a);
  const svg::Scene source = svg::read_svg_file(a.input);
  svg::NormalizeOptions no;
  no.canvas_size = a.canvas;
  const svg::Scene scene = svg::normalize(source, no);
  rig::RigOptions o;
  o.rho = a.rho;
  o.min_angle = a.min_angle;
  o.max_area = a.max_area;
  o.subdivide = a.subdivide;
  rig::KeypointInput given;
  bool have_given = false;
  if (!a.keypoints.empty()) {
    const rig::KeypointFile kf = rig::read_keypoint_svg_file(a.keypoints);
    const double w = kf.view_width > 0 ? kf.view_width : source.width;
    const double h = kf.view_height > 0 ? kf.view_height : source.height;
    given.keypoints = rig::frame_to_canvas(kf.points, kf.view_x, kf.view_y, w, h, a.canvas);
    have_given = true;
  } else if (!a.pose.empty()) {
    const rig::Pose13 pose = rig::read_coco_pose_file(a.pose);
    given.keypoints = rig::frame_to_canvas(pose.points, 0, 0, source.width, source.height, a.canvas);
    given.bones = pose.bones;
    have_given = true;
  }
  if (!a.skeleton.empty()) {
    if (!have_given) throw usage_error("--skeleton needs --keypoints (automatic rigs make their own bones)");
    given.bones = rig::read_skeleton_file(a.skeleton, static_cast<int>(given.keypoints.size()));
  }
  std::vector<rig::LayerSpec> layers;
  if (a.layers == "auto") {
    layers = rig::layers_from_groups(scene);
  } else if (!a.layers.empty()) {
    layers = rig::read_layer_json_file(a.layers, static_cast<int>(scene.paths.size()),
                                       have_given ? static_cast<int>(given.keypoints.size()) : -1);
    if (!have_given)
      for (auto& l : layers) l.keypoint_indices.clear();
  }
  const rig::Rig r = rig::rig_scene(scene, o, have_given ? &given : nullptr, layers, a.input);
  rig::write_rig_json(a.output, r, svg::write_svg(scene));
  if (!a.overlay.empty()) imageio::write_png(a.overlay, rig::render_rig_overlay(scene, r, a.overlay_scale));
  if (!a.export_keypoints.empty())
    core::write_file_atomic(a.export_keypoints, rig::keypoint_svg_string(r.keypoints, r.width, r.height));
  if (!a.export_skeleton.empty()) core::write_file_atomic(a.export_skeleton, rig::skeleton_string(r.bones));
  if (!a.export_layers.empty()) {
    std::vector<rig::LayerSpec> out;
    for (const auto& l : r.layers) out.push_back({l.name, l.paths, l.keypoint_indices});
    core::write_file_atomic(a.export_layers, rig::layer_json_string(out));
  }
  size_t verts = 0, tris = 0;
  for (const auto& l : r.layers) verts += l.mesh.vertices.size(), tris += l.mesh.triangles.size();
  std::fprintf(stderr, "rig: %zu keypoints, %zu bones, %zu layer(s), %zu vertices, %zu triangles, %zu points bound\n",
               r.keypoints.size(), r.bones.size(), r.layers.size(), verts, tris, r.bindings.size());
  for (const auto& w : r.warnings) std::fprintf(stderr, "rig: warning: %s\n", w.c_str());
}

}  // namespace

void add_rig_command(CLI::App& app) {
  auto args = std::make_shared<RigArgs>();
  CLI::App* cmd = app.add_subcommand("rig", "rig a clipart: keypoints, bones, triangle mesh, bound path points (rig.json)");
  cmd->add_option("input", args->input, "input SVG, or PNG with alpha (bitmap rig)")->required();
  cmd->add_option("-o,--output", args->output, "output rig.json")->required();
  auto* kp = cmd->add_option("--keypoints", args->keypoints, "keypoints: AniClipart *_keypoint.svg (circle centres)");
  cmd->add_option("--pose", args->pose, "keypoints: 17-point COCO pose JSON (face points merged, 13 points, 14 bones)")
      ->excludes(kp);
  cmd->add_option("--skeleton", args->skeleton, "bones: AniClipart *_skeleton.txt (0-based index pairs)");
  cmd->add_option("--layers", args->layers, "layers: AniClipart *_layer.json, or 'auto' (top-level SVG groups)");
  cmd->add_option("--rho", args->rho, "short-bone collapse factor (x mean bone length)")->check(CLI::Range(0.0, 10.0));
  cmd->add_option("--min-angle", args->min_angle, "mesh minimum angle, degrees")->check(CLI::Range(1.0, 30.0));
  cmd->add_option("--max-area", args->max_area, "mesh maximum triangle area, canvas px^2")->check(CLI::PositiveNumber);
  cmd->add_option("--canvas", args->canvas, "normalized square canvas size, px")->check(CLI::Range(16.0, 4096.0));
  cmd->add_flag("--subdivide", args->subdivide, "split path segments where they cross mesh edges before binding");
  cmd->add_option("--overlay", args->overlay, "write a PNG showing the clipart, mesh, bones and numbered keypoints");
  cmd->add_option("--overlay-scale", args->overlay_scale, "overlay size as a multiple of the canvas")
      ->check(CLI::Range(0.25, 8.0));
  cmd->add_option("--export-keypoints", args->export_keypoints, "also write the keypoints as *_keypoint.svg (canvas px)");
  cmd->add_option("--export-skeleton", args->export_skeleton, "also write the bones as *_skeleton.txt");
  cmd->add_option("--export-layers", args->export_layers, "also write the layers as *_layer.json (1-based indices)");
  cmd->callback([args] { run_rig(*args); });
}

}  // namespace aniclipart::cli
