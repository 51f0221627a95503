// A small real animation for the CLI tests: the dancer rigged by `aniclipart rig` (once per folder),
// then `aniclipart pose --anim` with every keypoint swaying sideways over 6 frames.
#pragma once

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "support/cli_runner.h"

namespace aniclipart::test {

/// d/rig.json (made if missing) and d/name/anim.json whose keypoint x moves by
/// amplitude · sin(2πf/6) · (200 − y) in frame f (0: every frame is the rest pose). `pose_args` are
/// extra `pose` options (e.g. "--fps 12"). Returns the anim.json path.
inline std::filesystem::path make_sway_animation(const std::filesystem::path& d, const std::string& name,
                                                 double amplitude, const std::string& pose_args = "") {
  const std::string dancer = std::string(ANICLIPART_SOURCE_DIR) + "/examples/clipart/dancer.svg";
  if (!std::filesystem::exists(d / "rig.json")) {
    const CliRun r = run_cli(ANICLIPART_CLI, "rig " + dancer + " -o " + (d / "rig.json").string());
    EXPECT_EQ(r.code, 0) << r.err;
  }
  const nlohmann::json rig = nlohmann::json::parse(slurp(d / "rig.json"));
  nlohmann::json frames = nlohmann::json::array();
  for (int f = 0; f < 6; ++f) {
    nlohmann::json kps = nlohmann::json::array();
    for (const auto& k : rig["keypoints"]) {
      const double x = k[0], y = k[1];
      kps.push_back({x + amplitude * std::sin(2 * M_PI * f / 6) * (200 - y), y});
    }
    frames.push_back(kps);
  }
  std::filesystem::create_directories(d / name);
  std::ofstream(d / name / "poses.json") << nlohmann::json{{"frames", frames}}.dump();
  const CliRun r = run_cli(ANICLIPART_CLI, "pose " + (d / "rig.json").string() + " --poses " +
                                               (d / name / "poses.json").string() + " --anim " +
                                               (d / name / "anim.json").string() + " " + pose_args);
  EXPECT_EQ(r.code, 0) << r.err;
  return d / name / "anim.json";
}

}  // namespace aniclipart::test
