// rig_input_file: SVG or PNG input + keypoint/skeleton/layer files → a rig.
#include "aniclipart/rig/rig_input.h"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "aniclipart/core/error.h"
#include "aniclipart/imageio/png.h"
#include "aniclipart/rig/human_template.h"
#include "aniclipart/rig/keypoint_files.h"
#include "aniclipart/rig/layers.h"
#include "aniclipart/svg/normalize.h"
#include "aniclipart/svg/read_svg.h"
#include "aniclipart/svg/write_svg.h"

namespace aniclipart::rig {
namespace {

// Given keypoints (and bones) mapped from the input's frame (frame_width × frame_height, or the
// keypoint file's own viewBox) onto the canvas; `have` false when none are given.
KeypointInput given_keypoints(const RigInputOptions& o, double frame_width, double frame_height, bool& have) {
  KeypointInput given;
  have = false;
  if (o.canvas_keypoints) {
    given = *o.canvas_keypoints;
    given.rig_template = "given";
    have = true;
    return given;
  }
  if (!o.keypoints.empty()) {
    const KeypointFile kf = read_keypoint_svg_file(o.keypoints);
    const double w = kf.view_width > 0 ? kf.view_width : frame_width;
    const double h = kf.view_height > 0 ? kf.view_height : frame_height;
    given.keypoints = frame_to_canvas(kf.points, kf.view_x, kf.view_y, w, h, o.canvas);
    have = true;
  } else if (!o.pose.empty()) {
    const Pose13 pose = read_coco_pose_file(o.pose);
    given.keypoints = frame_to_canvas(pose.points, 0, 0, frame_width, frame_height, o.canvas);
    given.bones = pose.bones;
    given.names = human_keypoint_names();
    given.rig_template = "pose";
    have = true;
  }
  if (!o.skeleton.empty()) {
    if (!have) throw usage_error("--skeleton needs --keypoints or --pose (automatic rigs make their own bones)");
    given.bones = read_skeleton_file(o.skeleton, static_cast<int>(given.keypoints.size()));
    if (given.rig_template == "pose") given.rig_template = "given";  // other bones: the names may not fit them
  }
  return given;
}

RigOptions rig_options(const RigInputOptions& o) {
  RigOptions r;
  r.rho = o.rho;
  r.rig_template = o.rig_template;
  r.min_angle = o.min_angle;
  r.max_area = o.max_area;
  r.subdivide = o.subdivide;
  r.bitmap_canvas = o.canvas;
  return r;
}

}  // namespace

bool is_png_input(const std::string& path) {
  if (imageio::is_png_file(path)) return true;
  std::string e = std::filesystem::path(path).extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return e == ".png";
}

RiggedInput rig_input_file(const std::string& input, const RigInputOptions& o) {
  RiggedInput out;
  bool have = false;
  if (is_png_input(input)) {
    if (!o.layers.empty()) throw input_error(input, "--layers needs an SVG input; a PNG is rigged as one bitmap layer");
    const imageio::ImageRgba8 image = imageio::read_png(input);
    out.image_width = image.width, out.image_height = image.height;
    const KeypointInput given = given_keypoints(o, image.width, image.height, have);
    RigOptions ro = rig_options(o);
    ro.subdivide = false;  // nothing to split in a bitmap
    out.rig = rig_bitmap(image, ro, have ? &given : nullptr, input);
    return out;
  }
  const svg::Scene source = svg::read_svg_file(input);
  svg::NormalizeOptions no;
  no.canvas_size = o.canvas;
  out.scene = svg::normalize(source, no);
  const KeypointInput given = given_keypoints(o, source.width, source.height, have);
  std::vector<LayerSpec> layers;
  if (o.layers == "auto") {
    layers = layers_from_groups(out.scene);
  } else if (!o.layers.empty()) {
    layers = read_layer_json_file(o.layers, static_cast<int>(out.scene.paths.size()),
                                  have ? static_cast<int>(given.keypoints.size()) : -1);
    if (!have)
      for (auto& l : layers) l.keypoint_indices.clear();
  }
  out.rig = rig_scene(out.scene, rig_options(o), have ? &given : nullptr, layers, input);
  out.scene_svg = svg::write_svg(out.scene);
  return out;
}

}  // namespace aniclipart::rig
