// A small rigged clipart for the anim tests: examples/clipart/dancer.svg normalized to 256² and
// rigged automatically (built once per test binary).
#pragma once

#include <string>

#include "aniclipart/anim/rigged.h"
#include <ATen/ATen.h>

#include "aniclipart/imageio/png.h"
#include "aniclipart/raster/render.h"
#include "aniclipart/rig/rig.h"
#include "aniclipart/svg/normalize.h"
#include "aniclipart/svg/read_svg.h"
#include "aniclipart/svg/write_svg.h"

namespace aniclipart::anim::testing {

inline const RiggedClipart& dancer() {
  static const RiggedClipart r = [] {
    const std::string path = std::string(ANICLIPART_SOURCE_DIR) + "/examples/clipart/dancer.svg";
    const svg::Scene scene = svg::normalize(svg::read_svg_file(path));
    const rig::Rig rig = rig::rig_scene(scene, rig::RigOptions{}, nullptr, {}, path);
    return make_rigged(rig, svg::write_svg(scene), path);
  }();
  return r;
}

/// The dancer rendered to a 256² PNG-like image and rigged as a bitmap (rig::rig_bitmap).
inline const imageio::ImageRgba8& dancer_image() {
  static const imageio::ImageRgba8 img = [] {
    const svg::Scene& s = dancer().scene;
    const at::Tensor rgba = raster::to_straight_rgba8(raster::render_scene(s, raster::fit_options(s, 256, 256))).contiguous();
    imageio::ImageRgba8 out;
    out.width = static_cast<int>(rgba.size(1)), out.height = static_cast<int>(rgba.size(0));
    out.pixels.assign(rgba.data_ptr<uint8_t>(), rgba.data_ptr<uint8_t>() + rgba.numel());
    return out;
  }();
  return img;
}

inline const RiggedClipart& bitmap_dancer() {
  static const RiggedClipart r = [] {
    const rig::Rig rig = rig::rig_bitmap(dancer_image(), rig::RigOptions{}, nullptr, "dancer.png");
    return make_rigged(rig, "", "dancer.png");
  }();
  return r;
}

}  // namespace aniclipart::anim::testing
