// `aniclipart pose rig.json --poses poses.json -o out.json [--anim anim.json]`: deforms every layer
// mesh of a rig to given keypoint targets per frame (ARAP, or the LBS baseline) and writes the
// deformed vertices; --anim writes the poses as an animation file (anim.json, trajectories of kind
// "frames") for `aniclipart export`; --frames-dir renders each frame to PNG (bitmap rigs: the image
// carried through the deformed mesh, raster::warp_texture).
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <ATen/ATen.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "aniclipart/anim/animation.h"
#include "aniclipart/anim/playback.h"
#include "aniclipart/core/atomic_file.h"
#include "aniclipart/core/error.h"
#include "aniclipart/rig/rig_json.h"
#include "aniclipart/video/png_sequence.h"
#include "commands.h"

namespace aniclipart::cli {
namespace {

using json = nlohmann::json;

struct PoseArgs {
  std::string rig, poses, output, method = "arap", frames_dir, anim;
  double handle_weight = 3000, fps = 8;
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

void run_pose(const PoseArgs& a) {
  if (a.method != "arap" && a.method != "lbs") throw usage_error("--method must be arap or lbs");
  if (!(a.handle_weight > 0) || !std::isfinite(a.handle_weight)) throw usage_error("--handle-weight must be > 0");
  if (!(a.fps > 0) || !std::isfinite(a.fps)) throw usage_error("--fps must be > 0");
  if (a.output.empty() && a.anim.empty() && a.frames_dir.empty())
    throw usage_error("nothing to write: give -o out.json, --anim anim.json and/or --frames-dir DIR");
  const std::string rig_text = core::read_file(a.rig);
  const rig::Rig r = rig::rig_from_json(rig_text, a.rig);
  if (r.layers.empty()) throw input_error(a.rig, "the rig has no layers");
  // The poses as an animation of explicit per-frame keypoints (no loop schedule).
  anim::Animation an;
  an.width = r.width, an.height = r.height;
  an.trajectory = anim::trajectory_from_tensor(read_poses(a.poses, r.keypoints.size()));
  an.frames = an.trajectory.size(0);
  an.fps = a.fps;
  an.loop_count = 0;
  an.kind = anim::TrajectoryKind::Frames;
  an.deformation = anim::parse_deform_method(a.method, "--method");
  an.handle_weight = a.handle_weight;
  an.rig_json = rig_text;
  an.settings_json = json{{"made_by", "aniclipart pose"}, {"rig", a.rig}, {"poses", a.poses}}.dump();
  const anim::Playback p = anim::play(an, a.rig);
  if (!a.output.empty()) {
    json out_layers = json::array();
    for (size_t l = 0; l < r.layers.size(); ++l) {
      const at::Tensor v = p.pose_layer_vertices[l].contiguous();  // [F, V, 2]
      const auto acc = v.accessor<double, 3>();
      json frames = json::array();
      for (int64_t f = 0; f < v.size(0); ++f) {
        json verts = json::array();
        for (int64_t i = 0; i < v.size(1); ++i) verts.push_back({acc[f][i][0], acc[f][i][1]});
        frames.push_back(std::move(verts));
      }
      out_layers.push_back({{"name", r.layers[l].name}, {"vertices", std::move(frames)}});
    }
    json out;
    out["method"] = a.method;
    out["handle_weight"] = a.handle_weight;
    out["layers"] = std::move(out_layers);
    core::write_file_atomic(a.output, out.dump() + "\n");
  }
  if (!a.frames_dir.empty()) {
    const int w = static_cast<int>(std::lround(r.width)), h = static_cast<int>(std::lround(r.height));
    std::filesystem::create_directories(a.frames_dir);
    video::write_png_sequence(a.frames_dir, anim::render_frames(p, w, h, std::nullopt));
  }
  if (!a.anim.empty()) anim::write_animation(a.anim, an);
}

}  // namespace

void add_pose_command(CLI::App& app) {
  auto args = std::make_shared<PoseArgs>();
  CLI::App* cmd = app.add_subcommand("pose", "deform a rig's meshes to keypoint targets per frame (ARAP or LBS)");
  cmd->add_option("rig", args->rig, "rig.json (aniclipart rig)")->required();
  cmd->add_option("--poses", args->poses, "poses.json: {\"frames\": [[[x, y] x K] x F]}")->required();
  cmd->add_option("-o,--output", args->output, "out.json: {\"layers\": [{\"vertices\": [[[x, y] x V] x F]}]}");
  cmd->add_option("--anim", args->anim, "also write an animation file (anim.json) of these poses, for `aniclipart export`");
  cmd->add_option("--fps", args->fps, "frames per second of the animation file")->capture_default_str();
  cmd->add_option("--handle-weight", args->handle_weight, "ARAP soft handle weight")->capture_default_str();
  cmd->add_option("--method", args->method, "arap (default) or lbs")->check(CLI::IsMember({"arap", "lbs"}));
  cmd->add_option("--frames-dir", args->frames_dir, "also render each frame to DIR/frame_NNNN.png");
  cmd->callback([args] { run_pose(*args); });
}

}  // namespace aniclipart::cli
