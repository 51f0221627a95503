// Shared test inputs: the hand-made dog clipart rigged with its given keypoints and skeleton, and a
// differentiable stand-in for the video guidance (an image loss that also draws from the generator).
#pragma once

#include <ATen/ATen.h>

#include <string>

#include "aniclipart/anim/rigged.h"
#include "aniclipart/animate/optimize.h"
#include "aniclipart/rig/keypoint_files.h"
#include "aniclipart/rig/layers.h"
#include "aniclipart/rig/rig.h"
#include "aniclipart/rig/rig_json.h"
#include "aniclipart/svg/normalize.h"
#include "aniclipart/svg/read_svg.h"
#include "aniclipart/svg/write_svg.h"
#include "test_paths.h"

namespace aniclipart::animate::test {

inline std::string dog_svg() { return aniclipart::test::data_path("rig/dog.svg"); }
inline std::string dog_keypoints() { return aniclipart::test::data_path("rig/dog_keypoint.svg"); }
inline std::string dog_skeleton() { return aniclipart::test::data_path("rig/dog_skeleton.txt"); }

/// The dog rigged with its keypoint and skeleton files (a coarse mesh: max area 120 px²).
inline anim::RiggedClipart rigged_dog() {
  const svg::Scene source = svg::read_svg_file(dog_svg());
  const svg::Scene scene = svg::normalize(source, svg::NormalizeOptions{});
  const rig::KeypointFile kf = rig::read_keypoint_svg_file(dog_keypoints());
  rig::KeypointInput kp;
  kp.keypoints = rig::frame_to_canvas(kf.points, kf.view_x, kf.view_y, kf.view_width, kf.view_height, 256);
  kp.bones = rig::read_skeleton_file(dog_skeleton(), static_cast<int>(kp.keypoints.size()));
  rig::RigOptions o;
  o.max_area = 120;
  const rig::Rig r = rig::rig_scene(scene, o, &kp, {}, dog_svg());
  return anim::rigged_from_json(rig::rig_to_json(r, svg::write_svg(scene)), "dog rig");
}

/// The hand-made man rigged in two layers (body, right forearm) with his keypoints and skeleton.
inline anim::RiggedClipart rigged_layered_man() {
  const std::string base = aniclipart::test::data_path("rig/man");
  const svg::Scene source = svg::read_svg_file(base + ".svg");
  const svg::Scene scene = svg::normalize(source, svg::NormalizeOptions{});
  const rig::KeypointFile kf = rig::read_keypoint_svg_file(base + "_keypoint.svg");
  rig::KeypointInput kp;
  kp.keypoints = rig::frame_to_canvas(kf.points, kf.view_x, kf.view_y, kf.view_width, kf.view_height, 256);
  kp.bones = rig::read_skeleton_file(base + "_skeleton.txt", static_cast<int>(kp.keypoints.size()));
  const std::vector<rig::LayerSpec> layers = rig::read_layer_json_file(
      base + "_layer.json", static_cast<int>(scene.paths.size()), static_cast<int>(kp.keypoints.size()));
  rig::RigOptions o;
  o.max_area = 120;
  const rig::Rig r = rig::rig_scene(scene, o, &kp, layers, base + ".svg");
  return anim::rigged_from_json(rig::rig_to_json(r, svg::write_svg(scene)), "man rig");
}

/// Options for fast tests: 4 frames at 32², one loop, 3 steps.
inline AnimateOptions small_options() {
  AnimateOptions o;
  o.prompt = "a dog wagging its tail";
  o.frames = 4;
  o.loop_count = 1;
  o.render_size = 32;
  o.steps = 3;
  o.checkpoint_every = 0;
  o.preview_every = 0;
  o.inter_dim = 16;
  return o;
}

/// Stand-in guidance: darkness of the frames against a fixed gradient image, scaled by a factor
/// drawn from the generator (so the step's randomness matters).
inline GuidanceTerms image_guidance(const at::Tensor& frames, at::Generator gen) {
  const int64_t h = frames.size(1), w = frames.size(2);
  const at::Tensor ramp = at::linspace(0, 1, w, at::kFloat).view({1, 1, w, 1}).expand({1, h, w, 3});
  const at::Tensor f = at::empty({1}, at::kFloat).uniform_(0.5, 1.5, gen);
  GuidanceTerms t;
  t.loss = ((frames - ramp).pow(2).mean() * 100 * f).reshape({});
  t.t = 7;
  return t;
}

}  // namespace aniclipart::animate::test
