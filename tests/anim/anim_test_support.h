// A small rigged clipart for the anim tests: examples/clipart/dancer.svg normalized to 256² and
// rigged automatically (built once per test binary).
#pragma once

#include <string>

#include "aniclipart/anim/rigged.h"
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

}  // namespace aniclipart::anim::testing
