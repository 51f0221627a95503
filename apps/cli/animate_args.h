// The `animate` command's options, shared by `animate` and `batch` (a job file's keys are exactly these
// options' long names), so the two can never disagree on a name, a default or a check.
#pragma once

#include <cstdint>
#include <string>

#include "aniclipart/animate/animate_options.h"

namespace CLI {
class App;
}

namespace aniclipart::cli {

/// What the animate options parse into, before finish_animate_options resolves them.
struct AnimateArgs {
  animate::AnimateOptions o;
  std::string output, resume, trajectory = "bezier:3", loss = "video-sds", formats = "gif,mp4,svg,lottie,html";
  std::string t_range = "50,948";
  int64_t stop_after = -1;
  bool no_mlp = false, no_augment = false, no_skeleton = false, no_pin_start = false, no_normalize_input = false;
  bool no_subdivide = false, quiet = false;
};

/// Registers every `animate` option on `cmd`, bound to `args` (which must outlive the parse).
void add_animate_options(CLI::App* cmd, AnimateArgs& args);

/// The AnimateOptions of parsed arguments: trajectory, loss, formats, t-range, flags resolved, the loss's own
/// defaults for what was not given (`cmd` tells what was given). Throws Error(Usage) naming the option.
animate::AnimateOptions finish_animate_options(AnimateArgs& args, CLI::App* cmd);

}  // namespace aniclipart::cli
