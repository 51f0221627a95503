// `aniclipart eval motion anim.json… [--json]`: the paper's vector metrics (motion vibrancy,
// temporal consistency, geometric deviation) of one or more animation files, or of every
// anim.json under a folder of runs, as one table.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "aniclipart/anim/animation.h"
#include "aniclipart/anim/playback.h"
#include "aniclipart/core/error.h"
#include "aniclipart/eval/animation_metrics.h"
#include "commands.h"

namespace aniclipart::cli {
namespace {

namespace fs = std::filesystem;

struct EvalMotionArgs {
  std::vector<std::string> inputs;
  bool json = false;
};

// anim.json files named directly, and every */anim.json (recursively, sorted) of a folder.
std::vector<std::string> animation_files(const std::vector<std::string>& inputs) {
  std::vector<std::string> out;
  for (const auto& in : inputs) {
    std::error_code ec;
    if (fs::is_directory(in, ec)) {
      std::vector<std::string> found;
      for (auto it = fs::recursive_directory_iterator(in, ec); !ec && it != fs::recursive_directory_iterator(); it.increment(ec))
        if (it->is_regular_file() && it->path().filename() == "anim.json") found.push_back(it->path().string());
      if (ec) throw input_error(in, str_cat("cannot list the folder: ", ec.message()));
      if (found.empty()) throw input_error(in, "no anim.json under this folder");
      std::sort(found.begin(), found.end());
      out.insert(out.end(), found.begin(), found.end());
    } else {
      out.push_back(in);
    }
  }
  return out;
}

void run_eval_motion(const EvalMotionArgs& a) {
  const std::vector<std::string> files = animation_files(a.inputs);
  nlohmann::json rows = nlohmann::json::array();
  std::vector<eval::MotionMetrics> metrics;
  for (const auto& f : files) {
    const anim::Animation an = anim::read_animation(f);
    const eval::MotionMetrics m = eval::animation_motion_metrics(anim::play(an, f));
    metrics.push_back(m);
    rows.push_back({{"file", f},
                    {"motion_vibrancy", m.motion_vibrancy},
                    {"temporal_consistency", m.temporal_consistency},
                    {"geometric_deviation", std::isnan(m.geometric_deviation) ? nlohmann::json(nullptr)
                                                                               : nlohmann::json(m.geometric_deviation)},
                    {"frames", m.frames},
                    {"keypoints", m.keypoints},
                    {"points", m.points}});
  }
  if (a.json) {
    std::cout << (rows.size() == 1 ? rows[0] : rows).dump(2) << "\n";
    return;
  }
  std::printf("%-40s %16s %20s %20s\n", "animation", "vibrancy (px)↑", "temporal cons. (px)↓", "geom. dev. (rad/px)↓");
  for (size_t i = 0; i < files.size(); ++i)
    std::printf("%-40s %16.4f %20.4f %20.6f\n", files[i].c_str(), metrics[i].motion_vibrancy,
                metrics[i].temporal_consistency, metrics[i].geometric_deviation);
}

}  // namespace

void add_eval_command(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("eval", "evaluate animations (vector motion metrics; CLIP / X-CLIP scores)");
  cmd->require_subcommand(1);
  auto margs = std::make_shared<EvalMotionArgs>();
  CLI::App* motion = cmd->add_subcommand(
      "motion", "motion vibrancy, temporal consistency and geometric deviation (the paper's vector metrics)");
  motion->add_option("anim", margs->inputs, "anim.json files, or folders of runs (every anim.json below)")->required();
  motion->add_flag("--json", margs->json, "print JSON instead of a table");
  motion->callback([margs] { run_eval_motion(*margs); });
}

}  // namespace aniclipart::cli
