// `aniclipart animate`: SVG + prompt → looping animation by video Score Distillation Sampling
// (docs/animate.md). `--resume OUT` continues a run folder with no other argument.
#include <CLI/CLI.hpp>

#include <memory>
#include <sstream>
#include <string>

#include "aniclipart/animate/animate_options.h"
#include "aniclipart/animate/run.h"
#include "aniclipart/core/error.h"
#include "animate_args.h"
#include "commands.h"

namespace aniclipart::cli {

namespace {

std::vector<std::string> split_list(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

void run_animate(AnimateArgs& a, CLI::App* cmd) {
  animate::RunControl control;
  control.stop_after = a.stop_after;
  control.progress = !a.quiet;
  if (!a.resume.empty()) {
    // Only run-control options may accompany --resume: the configuration comes from the run folder.
    for (const CLI::Option* opt : cmd->get_options())
      if (opt->count() > 0 && opt->get_name() != "--resume" && opt->get_name() != "--stop-after" &&
          opt->get_name() != "--quiet" && opt->get_name() != "--help")
        throw usage_error("--resume reads the configuration from " + a.resume + "/config.json; " + opt->get_name() +
                          " cannot be combined with it");
    animate::resume_run(a.resume, control);
    return;
  }
  if (a.o.input.empty()) throw usage_error("animate: the input SVG is required (or --resume OUT)");
  if (a.output.empty()) throw usage_error("animate: -o/--output OUT_DIR is required");
  animate::start_run(finish_animate_options(a, cmd), a.output, control);
}

}  // namespace

animate::AnimateOptions finish_animate_options(AnimateArgs& a, CLI::App* cmd) {
  animate::AnimateOptions& o = a.o;
  animate::parse_trajectory_spec(a.trajectory, o);
  o.loss = animate::parse_loss(a.loss);
  // Image SDS has its own defaults for what the user did not set (docs/guidance.md).
  if (o.loss == animate::LossKind::ImageSDS) {
    if (cmd->get_option("--guidance")->count() == 0) o.guidance_scale = animate::kImageSDSGuidance;
    if (cmd->get_option("--t-range")->count() == 0)
      a.t_range = std::to_string(animate::kImageSDSTMin) + "," + std::to_string(animate::kImageSDSTMax);
  }
  o.formats = split_list(a.formats);
  const std::vector<std::string> tr = split_list(a.t_range);
  if (tr.size() != 2) throw usage_error("--t-range must be MIN,MAX, got '" + a.t_range + "'");
  try {
    o.t_min = std::stoll(tr[0]);
    o.t_max = std::stoll(tr[1]);
  } catch (const std::exception&) {
    throw usage_error("--t-range must be two integers MIN,MAX, got '" + a.t_range + "'");
  }
  o.mlp = !a.no_mlp;
  o.augment = !a.no_augment;
  o.skeleton = !a.no_skeleton;
  o.pin_start = !a.no_pin_start;
  o.normalize_input = !a.no_normalize_input;
  o.rig.subdivide = !a.no_subdivide;
  return o;
}

void add_animate_options(CLI::App* cmd, AnimateArgs& args) {
  AnimateArgs* a = &args;
  animate::AnimateOptions& o = args.o;
  cmd->add_option("input", o.input, "input SVG");
  cmd->add_option("--prompt", o.prompt, "text describing the motion (required)");
  cmd->add_option("--negative-prompt", o.negative_prompt, "unconditional prompt (official: empty)");
  cmd->add_option("--model", o.model,
                  "text-to-video model: a diffusers folder or a Hugging Face id in the local cache "
                  "(default: $ANICLIPART_MODEL, then ali-vilab/text-to-video-ms-1.7b)");
  cmd->add_option("--variant", o.variant, "weight-file variant to load (e.g. fp16)");
  cmd->add_option("--xclip", o.xclip_model, "X-CLIP model folder (for --loss xclip)");
  cmd->add_option("--image-model", o.image_model,
                  "Stable Diffusion 1.x model for --loss image-sds: a diffusers folder or a Hugging Face id in the "
                  "local cache (default: $ANICLIPART_IMAGE_MODEL, then stable-diffusion-v1-5/stable-diffusion-v1-5, "
                  "runwayml/stable-diffusion-v1-5)");
  cmd->add_option("-o,--output", a->output, "run folder (config.json, rig.json, checkpoint, anim.json, outputs)");
  cmd->add_option("--resume", a->resume, "continue the run in this folder (its config.json; no other argument needed)");
  cmd->add_option("--stop-after", a->stop_after, "stop cleanly once this many steps are done (resumable)");
  // rigging (as `aniclipart rig`)
  auto* kp = cmd->add_option("--keypoints", o.rig.keypoints, "keypoints: AniClipart *_keypoint.svg (circle centres)");
  cmd->add_option("--pose", o.rig.pose, "keypoints: 17-point COCO pose JSON")->excludes(kp);
  cmd->add_option("--skeleton", o.rig.skeleton, "bones: AniClipart *_skeleton.txt (0-based pairs)");
  cmd->add_option("--layers", o.rig.layers, "layers: AniClipart *_layer.json, or 'auto' (top-level groups)");
  cmd->add_option("--rig", o.rig.rig, "use this rig.json (from `aniclipart rig`) instead of rigging");
  cmd->add_option("--rho", o.rig.rho, "automatic keypoints: keep skeleton bends deviating more than rho x the local "
                                      "half-width (larger: fewer keypoints)")->check(CLI::Range(0.0, 10.0));
  cmd->add_option("--template", o.rig.rig_template,
                  "automatic keypoints: 'human' = the 13-point person template, 'none' = template-free, 'auto' = "
                  "human when the silhouette has a person's layout")
      ->check(CLI::IsMember({"auto", "human", "none"}));
  cmd->add_option("--min-angle", o.rig.min_angle, "mesh minimum angle, degrees")->check(CLI::Range(1.0, 30.0));
  cmd->add_option("--max-area", o.rig.max_area, "mesh maximum triangle area, canvas px^2")->check(CLI::PositiveNumber);
  cmd->add_option("--canvas", o.rig.canvas, "normalized square canvas size, px")->check(CLI::Range(16.0, 4096.0));
  cmd->add_flag("--no-subdivide", a->no_subdivide, "do not split path segments at mesh edges");
  // video
  cmd->add_option("--frames", o.frames, "frames seen by the video model (24)");
  cmd->add_option("--fps", o.fps, "playback rate of the outputs (8)");
  cmd->add_option("--loop-count", o.loop_count, "ping-pong loops; Q = frames / (2 loops) unique poses (2)");
  cmd->add_option("--render-size", o.render_size, "square render size fed to the model, px (256)");
  // optimisation
  cmd->add_option("--steps", o.steps, "optimisation steps (500)");
  cmd->add_option("--lr", o.lr, "Adam base learning rate (0 = auto: 0.005 with the MLP, 0.5 without)");
  cmd->add_option("--lr-init", o.lr_init, "schedule shape: initial (0.002)");
  cmd->add_option("--lr-final", o.lr_final, "schedule shape: final (0.0008)");
  cmd->add_option("--lr-delay-mult", o.lr_delay_mult, "warm-up start factor (0.1)");
  cmd->add_option("--lr-delay-steps", o.lr_delay_steps, "warm-up steps (100)");
  cmd->add_flag("--const-lr", o.const_lr, "no learning-rate schedule");
  cmd->add_option("--loss", a->loss, "guidance: video-sds | image-sds (Stable Diffusion 1.5 per frame) | xclip");
  cmd->add_option("--guidance", o.guidance_scale, "classifier-free guidance scale (50; 100 with image-sds)");
  cmd->add_option("--t-range", a->t_range, "SDS timestep range MIN,MAX inclusive (50,948; 20,980 with image-sds)");
  cmd->add_option("--image-sds-size", o.image_sds_size, "image-sds: frames resized to this square size, px (512)");
  cmd->add_option("--image-sds-frames", o.image_sds_frames,
                  "image-sds: 'poses' = the unique poses only (default), 'all' = every frame")
      ->check(CLI::IsMember({"poses", "all"}));
  cmd->add_flag("--no-augment", a->no_augment, "no shared frame augmentation");
  cmd->add_flag("--same-noise-for-frames", o.same_noise_for_frames, "one noise frame for all frames");
  cmd->add_flag("--no-skeleton", a->no_skeleton, "no skeleton-fidelity loss");
  cmd->add_option("--skeleton-weight", o.skeleton_weight, "skeleton loss weight (25)");
  cmd->add_flag("--no-mlp", a->no_mlp, "optimise the control points directly (no PointMLP)");
  cmd->add_option("--inter-dim", o.inter_dim, "PointMLP width (128)");
  cmd->add_flag("--no-normalize-input", a->no_normalize_input, "PointMLP input in pixels (not / 256)");
  cmd->add_option("--mlp-dropout", o.mlp_dropout, "dropout on the PointMLP positional encoding (0.1)");
  cmd->add_option("--trajectory", a->trajectory, "bezier:N (order N, 3) | per-frame");
  cmd->add_flag("--no-pin-start", a->no_pin_start, "let the trajectories leave the rest pose at t = 0");
  cmd->add_option("--bezier-radius", o.bezier_radius, "random-walk spread of the initial control points, px (0.01)");
  cmd->add_option("--deformation", o.deformation, "arap | lbs | none (none: path points optimised directly)");
  cmd->add_option("--handle-weight", o.handle_weight, "ARAP soft handle weight (3000)");
  // run control
  cmd->add_option("--seed", o.seed, "random seed (1000); bit-identical results on the CPU");
  cmd->add_option("--checkpoint-every", o.checkpoint_every, "checkpoint every K steps (50; 0 = only at the end)");
  cmd->add_option("--preview-every", o.preview_every, "preview GIF every K steps (100; 0 = none)");
  cmd->add_option("--device", o.device, "cpu | cuda");
  cmd->add_option("--dtype", o.dtype, "model dtype: auto | float32 | float16 | bfloat16");
  cmd->add_option("--formats", a->formats, "final outputs, comma-separated: gif, mp4, webp, png (frames), sprite, svg, svg-frames, lottie (JSON), dotlottie, html");
  cmd->add_flag("-q,--quiet", a->quiet, "no progress bar");
}

void add_animate_command(CLI::App& app) {
  auto a = std::make_shared<AnimateArgs>();
  CLI::App* cmd = app.add_subcommand(
      "animate", "animate a clipart from a text prompt (video score distillation; writes a run folder with anim.json)");
  add_animate_options(cmd, *a);
  cmd->callback([a, cmd] { run_animate(*a, cmd); });
}

}  // namespace aniclipart::cli
