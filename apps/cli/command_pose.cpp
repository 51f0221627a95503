// `aniclipart pose rig.json --poses poses.json -o out.json`: deforms every layer mesh of a rig to
// given keypoint targets per frame (ARAP, or the LBS baseline) and writes the deformed vertices;
// --frames-dir also renders the warped scene of each frame to PNG (bitmap rigs: the image carried
// through the deformed mesh, raster::warp_texture).
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <ATen/ATen.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "aniclipart/core/atomic_file.h"
#include "aniclipart/core/error.h"
#include "aniclipart/deform/arap.h"
#include "aniclipart/deform/lbs.h"
#include "aniclipart/deform/warp.h"
#include "aniclipart/deform/warp_scene.h"
#include "aniclipart/imageio/png.h"
#include "aniclipart/raster/render.h"
#include "aniclipart/rig/bitmap.h"
#include "aniclipart/rig/rig_json.h"
#include "aniclipart/svg/read_svg.h"
#include "commands.h"

namespace aniclipart::cli {
namespace {

using json = nlohmann::json;

struct PoseArgs {
  std::string rig, poses, output, method = "arap", frames_dir;
  double handle_weight = 3000;
};

// {"frames": [[[x, y] × K] × F]} → [F, K, 2] float64; every problem names the file.
at::Tensor read_poses(const std::string& path, size_t num_keypoints) {
  json j;
  try {
    j = json::parse(core::read_file(path));
  } catch (const json::exception& e) {
    throw input_error(path, str_cat("not valid JSON: ", e.what()));
  }
  if (!j.is_object() || !j.contains("frames") || !j["frames"].is_array() || j["frames"].empty())
    throw input_error(path, "expected {\"frames\": [[[x, y] x K] x F]} with at least one frame");
  const json& frames = j["frames"];
  std::vector<double> values;
  for (size_t f = 0; f < frames.size(); ++f) {
    const json& fr = frames[f];
    if (!fr.is_array() || fr.size() != num_keypoints)
      throw input_error(path, str_cat("frame ", f, " has ", fr.is_array() ? fr.size() : 0, " keypoints; the rig has ",
                                      num_keypoints));
    for (size_t k = 0; k < fr.size(); ++k) {
      const json& p = fr[k];
      if (!p.is_array() || p.size() != 2 || !p[0].is_number() || !p[1].is_number())
        throw input_error(path, str_cat("frame ", f, " keypoint ", k, " is not [x, y]"));
      const double x = p[0].get<double>(), y = p[1].get<double>();
      if (!std::isfinite(x) || !std::isfinite(y))
        throw input_error(path, str_cat("frame ", f, " keypoint ", k, " is not finite"));
      values.push_back(x), values.push_back(y);
    }
  }
  return at::tensor(values, at::kDouble).reshape({static_cast<int64_t>(frames.size()),
                                                 static_cast<int64_t>(num_keypoints), 2});
}

at::Tensor points_tensor(const std::vector<svg::Vec2>& pts) {
  std::vector<double> v;
  for (const auto& p : pts) v.push_back(p.x), v.push_back(p.y);
  return at::tensor(v, at::kDouble).reshape({static_cast<int64_t>(pts.size()), 2});
}

at::Tensor triangles_tensor(const std::vector<std::array<int, 3>>& tris) {
  std::vector<int64_t> v;
  for (const auto& t : tris) v.insert(v.end(), {t[0], t[1], t[2]});
  return at::tensor(v, at::kLong).reshape({static_cast<int64_t>(tris.size()), 3});
}

// Deformed vertices [F, V, 2] of one layer; library check failures become input errors of the rig.
at::Tensor deform_layer(const rig::RigLayer& layer, const at::Tensor& poses, const PoseArgs& a, size_t index) {
  const int64_t nk = poses.size(1);
  if (layer.keypoint_indices.size() != layer.keypoint_vertices.size())
    throw input_error(a.rig, str_cat("layer ", index, ": keypoint_indices and keypoint_vertices differ in length"));
  std::vector<int64_t> kp, hv;
  for (size_t i = 0; i < layer.keypoint_indices.size(); ++i) {
    const int k = layer.keypoint_indices[i], v = layer.keypoint_vertices[i];
    if (k < 0 || k >= nk) throw input_error(a.rig, str_cat("layer ", index, ": keypoint index ", k, " out of range"));
    if (v < 0 || v >= static_cast<int>(layer.mesh.vertices.size()))
      throw input_error(a.rig, str_cat("layer ", index, ": keypoint vertex ", v, " out of range"));
    kp.push_back(k), hv.push_back(v);
  }
  const at::Tensor verts = points_tensor(layer.mesh.vertices), faces = triangles_tensor(layer.mesh.triangles);
  const at::Tensor handles = at::tensor(hv, at::kLong);
  const at::Tensor targets = poses.index_select(1, at::tensor(kp, at::kLong));
  try {
    if (a.method == "lbs") return deform::lbs_solve(deform::lbs_precompute(verts, faces, handles), targets);
    return deform::arap_solve(deform::arap_precompute(verts, faces, handles, a.handle_weight), targets);
  } catch (const Error& e) {
    if (e.kind() != ErrorKind::Usage) throw;
    throw input_error(a.rig, str_cat("layer ", index, " (", layer.name, "): ", e.what()));
  }
}

void write_frame_png(const at::Tensor& premultiplied, size_t f, const PoseArgs& a) {
  const at::Tensor rgba = raster::to_straight_rgba8(premultiplied.to(at::kFloat)).contiguous();
  imageio::ImageRgba8 img;
  img.width = static_cast<int>(rgba.size(1)), img.height = static_cast<int>(rgba.size(0));
  const auto* px = rgba.data_ptr<uint8_t>();
  img.pixels.assign(px, px + rgba.numel());
  char name[32];
  std::snprintf(name, sizeof name, "frame_%04zu.png", f);
  imageio::write_png((std::filesystem::path(a.frames_dir) / name).string(), img);
}

// A bitmap rig's image carried through the deformed mesh of each frame, DIR/frame_0000.png, …
void render_bitmap_frames(const rig::Rig& r, const at::Tensor& vertices, const PoseArgs& a) {
  at::Tensor frames;
  try {
    frames = rig::render_bitmap_frames(r, vertices);
  } catch (const Error& e) {
    if (e.kind() != ErrorKind::Usage) throw;
    throw input_error(a.rig, e.what());
  }
  std::filesystem::create_directories(a.frames_dir);
  for (int64_t f = 0; f < frames.size(0); ++f) write_frame_png(frames[f], static_cast<size_t>(f), a);
}

// The rig's bound scene (paints from "scene_svg", contours from "contours") warped per frame and
// rendered to DIR/frame_0000.png, …
void render_frames(const rig::Rig& r, const std::string& rig_text, const std::vector<at::Tensor>& layer_vertices,
                   const PoseArgs& a) {
  std::string scene_svg;
  try {
    const json j = json::parse(rig_text);
    if (j.contains("scene_svg") && j["scene_svg"].is_string()) scene_svg = j["scene_svg"].get<std::string>();
  } catch (const json::exception& e) {
    throw input_error(a.rig, e.what());
  }
  if (scene_svg.empty()) throw input_error(a.rig, "--frames-dir needs the rig's \"scene_svg\" (paints)");
  svg::Scene scene = svg::read_svg_string(scene_svg, a.rig + " (scene_svg)");
  for (auto& p : scene.paths) p.contours.clear();
  for (size_t c = 0; c < r.contours.size(); ++c) {
    const int p = r.contour_path[c];
    if (p < 0 || p >= static_cast<int>(scene.paths.size()))
      throw input_error(a.rig, str_cat("contour ", c, " refers to path ", p, " of ", scene.paths.size()));
    scene.paths[p].contours.push_back(r.contours[c]);
  }
  // Points are bound in contour order; regroup the per-path order used by warp_scene.
  std::vector<int64_t> order;
  std::vector<int64_t> start(r.contours.size() + 1, 0);
  for (size_t c = 0; c < r.contours.size(); ++c) start[c + 1] = start[c] + static_cast<int64_t>(r.contours[c].points.size());
  for (size_t p = 0; p < scene.paths.size(); ++p)
    for (size_t c = 0; c < r.contours.size(); ++c)
      if (r.contour_path[c] == static_cast<int>(p))
        for (int64_t i = start[c]; i < start[c + 1]; ++i) order.push_back(i);
  if (static_cast<int64_t>(r.bindings.size()) != start.back())
    throw input_error(a.rig, str_cat(r.bindings.size(), " bindings for ", start.back(), " contour points"));
  deform::PointBinding b;
  std::vector<int64_t> layer, tri;
  std::vector<double> bary;
  for (const auto& pb : r.bindings) {
    layer.push_back(pb.layer), tri.push_back(pb.triangle);
    bary.insert(bary.end(), pb.weights.begin(), pb.weights.end());
  }
  b.layer = at::tensor(layer, at::kLong);
  b.triangle = at::tensor(tri, at::kLong);
  b.bary = at::tensor(bary, at::kDouble).reshape({-1, 3});
  std::vector<at::Tensor> faces;
  for (const auto& l : r.layers) faces.push_back(triangles_tensor(l.mesh.triangles));
  at::Tensor pts = deform::warp_layered(layer_vertices, faces, b).index_select(1, at::tensor(order, at::kLong));
  const std::vector<svg::Scene> frames = deform::warp_scene(scene, pts);
  std::filesystem::create_directories(a.frames_dir);
  const int w = static_cast<int>(std::lround(r.width)), h = static_cast<int>(std::lround(r.height));
  for (size_t f = 0; f < frames.size(); ++f)
    write_frame_png(raster::render_scene(frames[f], raster::fit_options(frames[f], w, h)), f, a);
}

void run_pose(const PoseArgs& a) {
  if (a.method != "arap" && a.method != "lbs") throw usage_error("--method must be arap or lbs");
  if (!(a.handle_weight > 0) || !std::isfinite(a.handle_weight)) throw usage_error("--handle-weight must be > 0");
  const std::string rig_text = core::read_file(a.rig);
  const rig::Rig r = rig::rig_from_json(rig_text, a.rig);
  if (r.layers.empty()) throw input_error(a.rig, "the rig has no layers");
  const at::Tensor poses = read_poses(a.poses, r.keypoints.size());
  std::vector<at::Tensor> layer_vertices;
  json out_layers = json::array();
  for (size_t l = 0; l < r.layers.size(); ++l) {
    at::Tensor v = deform_layer(r.layers[l], poses, a, l).contiguous();  // [F, V, 2]
    layer_vertices.push_back(v);
    const auto acc = v.accessor<double, 3>();
    json frames = json::array();
    for (int64_t f = 0; f < v.size(0); ++f) {
      json verts = json::array();
      for (int64_t i = 0; i < v.size(1); ++i) verts.push_back({acc[f][i][0], acc[f][i][1]});
      frames.push_back(std::move(verts));
    }
    out_layers.push_back({{"name", r.layers[l].name}, {"vertices", std::move(frames)}});
  }
  if (!a.frames_dir.empty()) {
    if (rig::is_bitmap_rig(r))
      render_bitmap_frames(r, layer_vertices.at(0), a);
    else
      render_frames(r, rig_text, layer_vertices, a);
  }
  json out;
  out["method"] = a.method;
  out["handle_weight"] = a.handle_weight;
  out["layers"] = std::move(out_layers);
  core::write_file_atomic(a.output, out.dump() + "\n");
}

}  // namespace

void add_pose_command(CLI::App& app) {
  auto args = std::make_shared<PoseArgs>();
  CLI::App* cmd = app.add_subcommand("pose", "deform a rig's meshes to keypoint targets per frame (ARAP or LBS)");
  cmd->add_option("rig", args->rig, "rig.json (aniclipart rig)")->required();
  cmd->add_option("--poses", args->poses, "poses.json: {\"frames\": [[[x, y] x K] x F]}")->required();
  cmd->add_option("-o,--output", args->output, "out.json: {\"layers\": [{\"vertices\": [[[x, y] x V] x F]}]}")->required();
  cmd->add_option("--handle-weight", args->handle_weight, "ARAP soft handle weight")->capture_default_str();
  cmd->add_option("--method", args->method, "arap (default) or lbs")->check(CLI::IsMember({"arap", "lbs"}));
  cmd->add_option("--frames-dir", args->frames_dir, "also render each frame to DIR/frame_NNNN.png");
  cmd->callback([args] { run_pose(*args); });
}

}  // namespace aniclipart::cli
