// Every setting of `aniclipart animate`, with the official AniClipart defaults (the reference
// scripts' values, reference-implementation.md §1.1), and its JSON form (the run folder's
// config.json). docs/animate.md documents each option.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace aniclipart::animate {

/// How the keypoint motion is parameterised.
enum class TrajectoryMode {
  Bezier,    ///< one Bézier curve of order `order` per keypoint (official)
  PerFrame,  ///< ablation: every unique pose's keypoints free
};

/// The guidance loss.
enum class LossKind {
  VideoSDS,  ///< video SDS with the text-to-video model (official)
  XCLIP,     ///< ablation: X-CLIP video-text similarity
  ImageSDS,  ///< ablation: image SDS per frame with Stable Diffusion 1.5 (the paper's "Image SDS Loss" row)
};

/// Defaults that depend on the loss: the guidance scale and timestep range of image SDS (DreamFusion /
/// VectorFusion: s = 100, t ∈ [20, 980]) differ from the official video SDS's (s = 50, t ∈ [50, 948]).
constexpr double kImageSDSGuidance = 100;
constexpr int64_t kImageSDSTMin = 20, kImageSDSTMax = 980;

/// The rigging inputs and settings (as `aniclipart rig`).
struct RigInputs {
  std::string rig;        ///< an existing rig.json (skips rigging), or empty
  std::string keypoints;  ///< AniClipart *_keypoint.svg, or empty (automatic)
  std::string pose;       ///< 17-point COCO pose JSON, or empty
  std::string skeleton;   ///< *_skeleton.txt (needs keypoints or pose), or empty
  std::string layers;     ///< *_layer.json, "auto", or empty
  double rho = 0.75, min_angle = 20, max_area = 30, canvas = 256;
  std::string rig_template = "auto";  ///< automatic keypoints: person template auto|human|none
  bool subdivide = true;  ///< split path segments at mesh edges (official need_subdivide, on in the scripts)
};

struct AnimateOptions {
  // inputs
  std::string input;            ///< the clipart (SVG)
  std::string prompt;           ///< the text prompt (required)
  std::string negative_prompt;  ///< the unconditional prompt (official: "")
  std::string model;            ///< directory, Hugging Face id, or empty ($ANICLIPART_MODEL)
  std::string variant;          ///< weight-file variant ("fp16"), empty: the plain files
  std::string xclip_model;      ///< X-CLIP model folder (--loss xclip)
  std::string image_model;      ///< Stable Diffusion 1.x folder or Hugging Face id (--loss image-sds); empty:
                                ///< $ANICLIPART_IMAGE_MODEL, then the SD 1.5 ids in the Hugging Face cache
  RigInputs rig;
  // video
  int64_t frames = 24;       ///< N frames seen by the video model
  double fps = 8;            ///< playback rate of the outputs
  int64_t loop_count = 2;    ///< ping-pong loops (Q = N / 2L unique poses)
  int64_t render_size = 256; ///< square render size fed to the model (px); the canvas is scaled to it
  // optimisation
  int64_t steps = 500;        ///< optimiser updates (official num_iter; its loop runs num_iter + 1, see docs)
  double lr = 0;              ///< Adam base lr; 0 = auto: 0.005 with the MLP, 0.5 without (the README's advice)
  double lr_init = 0.002, lr_final = 0.0008, lr_delay_mult = 0.1;  ///< schedule shape
  int64_t lr_delay_steps = 100;
  bool const_lr = false;
  // guidance
  LossKind loss = LossKind::VideoSDS;
  double guidance_scale = 50;
  int64_t t_min = 50, t_max = 948;
  bool augment = true;
  bool same_noise_for_frames = false;
  int64_t image_sds_size = 512;          ///< image SDS: frames resized to this square size (512 → 64² latents)
  std::string image_sds_frames = "poses";  ///< image SDS: "poses" (the Q unique poses) or "all" (the N frames)
  // regularisation
  bool skeleton = true;
  double skeleton_weight = 25;
  // parameterisation
  bool mlp = true;
  int64_t inter_dim = 128;
  bool normalize_input = true;
  double mlp_dropout = 0.1;
  TrajectoryMode trajectory = TrajectoryMode::Bezier;
  int order = 3;
  bool pin_start = true;
  double bezier_radius = 0.01;
  // deformation
  std::string deformation = "arap";  ///< arap | lbs | none
  double handle_weight = 3000;
  // run control
  uint64_t seed = 1000;
  int64_t checkpoint_every = 50;  ///< 0: only at the end, on --stop-after and on Ctrl-C
  int64_t preview_every = 100;    ///< 0: no previews
  std::string device = "cpu";     ///< cpu | cuda
  std::string dtype = "auto";     ///< auto (float16 on CUDA, float32 on the CPU) | float32 | float16 | bfloat16
  std::vector<std::string> formats{"gif", "mp4", "svg", "lottie", "html"};
};

/// Checks ranges and combinations. Throws aniclipart::Error(Usage) naming the option.
void validate_options(const AnimateOptions& options);

/// The Adam base learning rate actually used (resolves lr = 0).
double effective_lr(const AnimateOptions& options);

/// The model dtype name actually used ("float32", "float16", "bfloat16"; resolves "auto").
std::string effective_dtype(const AnimateOptions& options);

/// "bezier:3" / "per-frame" ↔ (mode, order). parse throws usage_error for anything else.
std::string trajectory_spec(const AnimateOptions& options);
void parse_trajectory_spec(const std::string& spec, AnimateOptions& options);

/// "video-sds" / "xclip" / "image-sds" ↔ LossKind. parse throws usage_error for anything else.
std::string loss_name(LossKind kind);
LossKind parse_loss(const std::string& name);

/// The configuration as a JSON object (every option, including the inputs' paths).
std::string options_to_json(const AnimateOptions& options);

/// Parses options_to_json output back (missing keys keep their defaults). Throws input_error(file, …).
AnimateOptions options_from_json(const std::string& text, const std::string& file);

}  // namespace aniclipart::animate
