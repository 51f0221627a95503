// A whole `aniclipart animate` run in a run folder: rigging, the model, config.json, rig.json, the
// optimisation with checkpoints, previews, Ctrl-C handling, anim.json and the exported formats;
// and resuming such a folder to exactly the result of an uninterrupted run (docs/animate.md).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "aniclipart/animate/animate_options.h"
#include "aniclipart/animate/optimize.h"

namespace aniclipart::animate {

/// How a run is driven (not part of the configuration: a resumed run may stop elsewhere).
/// Guidance models loaded once and reused by every run that asks for the same model, variant, device and
/// dtype (a batch of runs in one process: the weights are read once; each run embeds its own prompt).
class GuidanceCache {
 public:
  GuidanceCache();
  ~GuidanceCache();
  GuidanceCache(const GuidanceCache&) = delete;
  GuidanceCache& operator=(const GuidanceCache&) = delete;
  /// The guidance loss of `options` (video SDS, image SDS or X-CLIP), loading its model the first time.
  GuidanceFn make(const AnimateOptions& options);
  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

struct RunControl {
  int64_t stop_after = -1;  ///< stop cleanly once this many steps are done (a resumable checkpoint); < 0: run to the end
  bool progress = true;     ///< progress bar and messages on stderr
  /// Replaces the guidance built from options.model (tests with a stand-in loss). Called once per run.
  std::function<GuidanceFn(const AnimateOptions&)> guidance_factory;
  /// Loaded models to reuse across runs (null: the run loads its own). Ignored with guidance_factory.
  GuidanceCache* models = nullptr;
  /// Called after every step (tests, benchmarks, the studio's progress).
  std::function<void(const StepReport&, const AnimationOptimizer&)> on_step;
  /// Whether the run installs its own SIGINT/SIGTERM handlers (the first signal stops it resumably). A host
  /// with its own signal handling (the studio server) turns this off and uses should_stop.
  bool handle_signals = true;
  /// Polled after every step: true stops the run as Ctrl-C does (checkpoint and anim.json written,
  /// RunResult::interrupted set), so it can be resumed (the studio's Stop button).
  std::function<bool()> should_stop;
};

struct RunResult {
  int64_t steps_done = 0;
  bool complete = false;     ///< all steps done and the final outputs written
  bool interrupted = false;  ///< stopped by SIGINT/SIGTERM (checkpoint written)
  std::vector<std::string> outputs;  ///< files written at the end (anim.json first)
};

/// The clear error for a missing or incomplete text-to-video model: which files are missing, how to
/// obtain the weights (Hugging Face ali-vilab/text-to-video-ms-1.7b, CC-BY-NC-4.0) and where the tool
/// looked. Returns the model directory. Throws Error(BadInput) (exit code 2).
std::string require_t2v_model(const std::string& spec);

/// The same for --loss image-sds: a Stable Diffusion 1.x pipeline folder (--image-model DIR or id, else
/// $ANICLIPART_IMAGE_MODEL, else stable-diffusion-v1-5/stable-diffusion-v1-5 or runwayml/stable-diffusion-v1-5
/// in the Hugging Face cache; licence CreativeML OpenRAIL-M). Returns the folder; Error(BadInput) otherwise.
std::string require_image_model(const std::string& spec);

/// Starts a run in `out_dir` (created; an existing run folder with a checkpoint is refused — use
/// resume_run). Writes config.json and rig.json first, then optimises.
RunResult start_run(const AnimateOptions& options, const std::string& out_dir, const RunControl& control = {});

/// Continues the run in `out_dir` from its checkpoint (configuration read from config.json, rig from
/// rig.json). Throws input_error naming the missing or malformed file.
RunResult resume_run(const std::string& out_dir, const RunControl& control = {});

/// Output file name in the run folder for an export format ("gif" → "animation.gif", ...).
std::string output_name(const std::string& format);

}  // namespace aniclipart::animate
