// `aniclipart rig`: SVG → rig.json (keypoints, bones, meshes, bindings), optionally an overlay PNG;
// PNG (with alpha) → a bitmap rig.json (keypoints, bones, one mesh, the image itself).
#include <CLI/CLI.hpp>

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
#include "aniclipart/rig/rig_input.h"
#include "aniclipart/rig/rig_json.h"
#include "aniclipart/rig/rig_quality.h"
#include "commands.h"

namespace aniclipart::cli {

namespace {

struct RigArgs {
  std::string input, output, keypoints, pose, skeleton, layers, overlay, export_keypoints, export_skeleton, export_layers;
  std::string rig_template = "auto";
  double rho = 0.75, min_angle = 20, max_area = 30, canvas = 256, overlay_scale = 2;
  bool subdivide = false;
};

// The rig as text on stdout: template, keypoints (index, name, position), bones, parts and bone quality.
void print_rig_listing(const rig::Rig& r) {
  const rig::RigQuality q = rig::assess_rig(r);
  std::printf("template: %s\n", r.rig_template.c_str());
  for (const auto& n : r.notes) std::printf("  %s\n", n.c_str());
  auto name = [&](int k) { return r.keypoint_names.empty() || r.keypoint_names[k].empty() ? std::string() : r.keypoint_names[k]; };
  std::printf("keypoints: %zu\n", r.keypoints.size());
  for (size_t k = 0; k < r.keypoints.size(); ++k)
    std::printf("  %3zu %-15s (%.2f, %.2f)\n", k, name(static_cast<int>(k)).c_str(), r.keypoints[k].x, r.keypoints[k].y);
  std::printf("bones: %zu\n", r.bones.size());
  for (size_t b = 0; b < r.bones.size(); ++b) {
    const auto& bone = r.bones[b];
    std::string label;
    if (!name(bone[0]).empty() && !name(bone[1]).empty()) label = name(bone[0]) + " - " + name(bone[1]);
    std::printf("  %3d %3d  %5.1f%% inside  %s\n", bone[0], bone[1], 100 * q.bone_inside[b], label.c_str());
  }
  std::printf("parts: %d, %d of them one connected skeleton, %d of them one tree%s; bones inside the mesh: mean %.1f%%, "
              "min %.1f%%\n",
              q.parts, q.connected_parts, q.tree_parts, q.cycles_allowed ? " (the template's cycles are by design)" : "",
              100 * q.mean_inside, 100 * q.min_inside);
  for (const auto& p : q.problems) std::printf("  %s\n", p.c_str());
}

void run_rig(const RigArgs& a) {
  const bool png = rig::is_png_input(a.input);
  if (png) {  // options that only make sense for vector paths
    const char* vector_only = !a.layers.empty()         ? "--layers"
                              : a.subdivide              ? "--subdivide"
                              : !a.overlay.empty()       ? "--overlay"
                              : !a.export_layers.empty() ? "--export-layers"
                                                         : nullptr;
    if (vector_only)
      throw input_error(a.input, str_cat(vector_only, " needs an SVG input; a PNG is rigged as one bitmap layer"));
  }
  rig::RigInputOptions o;
  o.keypoints = a.keypoints, o.pose = a.pose, o.skeleton = a.skeleton, o.layers = a.layers;
  o.rho = a.rho, o.min_angle = a.min_angle, o.max_area = a.max_area, o.canvas = a.canvas;
  o.subdivide = a.subdivide;
  o.rig_template = rig::rig_template_from_name(a.rig_template);
  const rig::RiggedInput in = rig::rig_input_file(a.input, o);
  const rig::Rig& r = in.rig;
  rig::write_rig_json(a.output, r, in.scene_svg);
  if (!a.overlay.empty()) imageio::write_png(a.overlay, rig::render_rig_overlay(in.scene, r, a.overlay_scale));
  if (!a.export_keypoints.empty())
    core::write_file_atomic(a.export_keypoints, rig::keypoint_svg_string(r.keypoints, r.width, r.height));
  if (!a.export_skeleton.empty()) core::write_file_atomic(a.export_skeleton, rig::skeleton_string(r.bones));
  if (!a.export_layers.empty()) {
    std::vector<rig::LayerSpec> out;
    for (const auto& l : r.layers) out.push_back({l.name, l.paths, l.keypoint_indices});
    core::write_file_atomic(a.export_layers, rig::layer_json_string(out));
  }
  print_rig_listing(r);
  if (png) {
    std::fprintf(stderr, "rig: bitmap %dx%d, %zu keypoints, %zu bones, %zu vertices, %zu triangles\n", in.image_width,
                 in.image_height, r.keypoints.size(), r.bones.size(), r.layers[0].mesh.vertices.size(),
                 r.layers[0].mesh.triangles.size());
    for (const auto& w : r.warnings) std::fprintf(stderr, "rig: warning: %s\n", w.c_str());
    return;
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
  cmd->add_option("--rho", args->rho, "automatic keypoints: keep skeleton bends deviating more than rho x the local "
                                      "half-width (larger: fewer keypoints)")->check(CLI::Range(0.0, 10.0));
  cmd->add_option("--template", args->rig_template,
                  "automatic keypoints: 'human' = the 13-point person template, 'none' = template-free, 'auto' = "
                  "human when the silhouette has a person's layout")
      ->check(CLI::IsMember({"auto", "human", "none"}));
  cmd->add_option("--min-angle", args->min_angle, "mesh minimum angle, degrees")->check(CLI::Range(1.0, 30.0));
  cmd->add_option("--max-area", args->max_area, "mesh maximum triangle area, canvas px^2")->check(CLI::PositiveNumber);
  cmd->add_option("--canvas", args->canvas, "normalized square canvas size, px")->check(CLI::Range(16.0, 4096.0));
  cmd->add_flag("--subdivide", args->subdivide, "split path segments where they cross mesh edges before binding");
  cmd->add_option("--overlay", args->overlay, "write a PNG showing the clipart, mesh, bones and numbered (and named) keypoints");
  cmd->add_option("--overlay-scale", args->overlay_scale, "overlay size as a multiple of the canvas")
      ->check(CLI::Range(0.25, 8.0));
  cmd->add_option("--export-keypoints", args->export_keypoints, "also write the keypoints as *_keypoint.svg (canvas px)");
  cmd->add_option("--export-skeleton", args->export_skeleton, "also write the bones as *_skeleton.txt");
  cmd->add_option("--export-layers", args->export_layers, "also write the layers as *_layer.json (1-based indices)");
  cmd->callback([args] { run_rig(*args); });
}

}  // namespace aniclipart::cli
