// The optimisation loop of `aniclipart animate` (reference-implementation.md §1.3–§1.4, §3, §7, §9):
// parameters (PointMLP or direct) → keypoints at the Q unique pose times → deformation (ARAP / LBS,
// or path points directly) → differentiable render (float32) over white → loop schedule → N frames →
// guidance loss (video SDS) + λ · skeleton loss → backward → Adam → learning-rate schedule.
// Every random draw of step s comes from one generator seeded from (seed, s), so a run is
// bit-identical for a seed on the CPU and a resumed run continues exactly.
#pragma once

#include <ATen/core/Generator.h>
#include <ATen/core/Tensor.h>

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "aniclipart/anim/animation.h"
#include "aniclipart/anim/deformer.h"
#include "aniclipart/rig/bitmap.h"
#include "aniclipart/anim/rigged.h"
#include "aniclipart/animate/animate_options.h"
#include "aniclipart/motion/loop_schedule.h"
#include "aniclipart/raster/rasterize.h"
#include "aniclipart/raster/rasterize_filtered.h"

namespace aniclipart::animate {

/// What a guidance loss returns for one step.
struct GuidanceTerms {
  at::Tensor loss;       ///< 0-d, differentiable w.r.t. the frames (any device)
  int64_t t = -1;        ///< diffusion timestep drawn (−1 if none)
  double grad_norm = 0;  ///< ‖g‖ of the injected gradient (0 if none)
};

/// A guidance loss: frames #N by H by W by 3 float32 RGB in [0, 1] on white (differentiable) and the
/// step's generator (all its randomness must come from it) → loss terms.
using GuidanceFn = std::function<GuidanceTerms(const at::Tensor& frames, at::Generator gen)>;

/// The deterministic 64-bit seed of step `step` of a run with seed `seed` (splitmix64 of both).
/// Distinct tags (e.g. the step count) give independent streams.
uint64_t step_seed(uint64_t seed, uint64_t step);

/// A CPU generator seeded with `seed`.
at::Generator make_cpu_generator(uint64_t seed);

/// The static part of the problem, built once from the rigged clipart and the options.
struct AnimateProblem {
  anim::RiggedClipart rigged;
  anim::DeformMethod method = anim::DeformMethod::Arap;
  anim::Deformer deformer;             ///< unused for DeformMethod::None
  raster::RasterLayout layout;         ///< render_size × render_size, transparent background
  at::Tensor colors;                   ///< #L by 4 float32 layer colours
  bool filtered = false;               ///< the scene has filter effects: rendered by stages instead
  raster::FilteredLayout stages;       ///< filtered scenes (raster::rasterize_filtered)
  double scale_x = 1, scale_y = 1;     ///< canvas px → render px
  motion::LoopSchedule schedule;       ///< N frames → Q poses
  at::Tensor pose_times;               ///< #Q float64
  at::Tensor rest_keypoints;           ///< #K by 2 float64
  at::Tensor rest_points;              ///< #P by 2 float64, bound-scene order
  std::vector<std::array<int, 2>> bones;
  bool bitmap = false;                 ///< a bitmap (PNG) rig: frames are the texture warped by layer 0's mesh
  rig::BitmapMesh bitmap_mesh;         ///< bitmap rigs: texture, rest vertices, faces, render_size placement
};

/// Builds the problem. Throws input_error(file, …) if the rig cannot be deformed (naming the layer),
/// usage errors for impossible options.
AnimateProblem make_problem(const anim::RiggedClipart& rigged, const AnimateOptions& options,
                            const std::string& file = "");

/// Renders per-pose scene points (#Q by #P by 2, canvas pixels, any floating dtype, differentiable) to
/// #Q by R by R by 3 float32 RGB composited over white, differentiable w.r.t. the points. For bitmap
/// rigs the "scene points" are layer 0's deformed mesh vertices (#Q by #V by 2) and the frames the
/// texture carried through them (raster::warp_texture).
at::Tensor render_poses(const AnimateProblem& problem, const at::Tensor& scene_points);

/// One step's numbers.
struct StepReport {
  int64_t step = 0;        ///< the step just done (0-based)
  double loss = 0;         ///< total
  double guidance = 0;     ///< guidance loss value
  double skeleton = 0;     ///< skeleton loss value (unweighted; 0 when off)
  int64_t t = -1;          ///< SDS timestep
  double grad_norm = 0;    ///< ‖g‖ reported by the guidance
  double param_grad_norm = 0;  ///< ‖∂loss/∂parameters‖ (all optimised tensors)
  double lr = 0;           ///< learning rate used by this step's update
};

/// The optimisation state: parameters, Adam, step counter.
class AnimationOptimizer {
 public:
  /// Initialises the parameters from options.seed (trajectory random walk, MLP weights). `problem`
  /// must outlive the optimizer (it is referenced, not copied).
  AnimationOptimizer(const AnimateProblem& problem, const AnimateOptions& options);
  ~AnimationOptimizer();
  AnimationOptimizer(const AnimationOptimizer&) = delete;
  AnimationOptimizer& operator=(const AnimationOptimizer&) = delete;

  /// The next step to run (0 at start; = steps done).
  int64_t next_step() const { return next_step_; }

  /// Runs step next_step(): forward, loss, backward, Adam update, schedule. Throws Error(Internal)
  /// if the loss is not finite.
  StepReport step(const GuidanceFn& guidance);

  /// The current per-pose keypoints (#Q by #K by 2 float64) and scene points (#Q by #P by 2
  /// float64), without dropout and without autograd (what anim.json plays back).
  at::Tensor current_pose_keypoints() const;
  at::Tensor current_scene_points() const;

  /// The current animation (anim.json content); `settings_json` is stored as its settings.
  anim::Animation animation(const std::string& settings_json) const;

  /// The optimised tensors (MLP weights or direct points), in a fixed order; their .grad() holds the
  /// last step's gradient.
  std::vector<at::Tensor> parameters() const;

  /// Writes <dir>/checkpoint.safetensors (parameters, Adam moments) and <dir>/checkpoint.json (step,
  /// Adam step counts, a digest of the configuration), each atomically.
  void save_checkpoint(const std::string& dir) const;
  /// Restores a checkpoint written by save_checkpoint for the same problem and options. Throws
  /// input_error naming the file on a mismatch.
  void load_checkpoint(const std::string& dir);

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
  int64_t next_step_ = 0;
};

}  // namespace aniclipart::animate
