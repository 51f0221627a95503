// A run folder: config.json, rig.json, checkpoints, previews, anim.json, exports; resume.
#include "aniclipart/animate/run.h"

#include <ATen/ATen.h>

#include <atomic>
#include <csignal>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>

#include "aniclipart/anim/export_animation.h"
#include "aniclipart/anim/rigged.h"
#include "aniclipart/core/atomic_file.h"
#include "aniclipart/core/error.h"
#include "aniclipart/core/progress.h"
#include "aniclipart/guidance/augment.h"
#include "aniclipart/guidance/image_sds.h"
#include "aniclipart/guidance/video_sds.h"
#include "aniclipart/guidance/xclip_loss.h"
#include "aniclipart/models/io/model_resolve.h"
#include "aniclipart/models/pipeline/text_to_image.h"
#include "aniclipart/models/unet2d/unet2d_config.h"
#include "aniclipart/models/pipeline/text_to_video.h"
#include "aniclipart/motion/loop_schedule.h"
#include "aniclipart/rig/rig.h"
#include "aniclipart/rig/rig_input.h"
#include "aniclipart/rig/rig_json.h"

namespace fs = std::filesystem;

namespace aniclipart::animate {
namespace {

// ---- Ctrl-C: the first SIGINT/SIGTERM sets a flag the loop checks after each step; a second one
// falls through to the previous handler (temporary-file cleanup, then the default action).
volatile std::sig_atomic_t g_stop_signal = 0;
using Handler = void (*)(int);
Handler g_prev_int = SIG_DFL, g_prev_term = SIG_DFL;

extern "C" void on_stop_signal(int sig) {
  g_stop_signal = sig;
  std::signal(SIGINT, g_prev_int);
  std::signal(SIGTERM, g_prev_term);
}

struct InterruptGuard {
  InterruptGuard() {
    g_stop_signal = 0;
    g_prev_int = std::signal(SIGINT, on_stop_signal);
    g_prev_term = std::signal(SIGTERM, on_stop_signal);
    if (g_prev_int == SIG_ERR) g_prev_int = SIG_DFL;
    if (g_prev_term == SIG_ERR) g_prev_term = SIG_DFL;
  }
  ~InterruptGuard() {
    std::signal(SIGINT, g_prev_int);
    std::signal(SIGTERM, g_prev_term);
  }
};

std::string join(const fs::path& a, const std::string& b) { return (a / b).string(); }

bool exists_file(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}


// What a guidance model folder must be, where to look for it, and how to get it.
struct ModelKind {
  std::string what;                  // "text-to-video model"
  std::string option;                // "--model"
  std::string env;                   // "ANICLIPART_MODEL"
  std::vector<std::string> repos;    // Hugging Face ids tried in the cache, in order
  std::string obtain;                // how to get the weights, licence
  std::vector<std::pair<std::string, std::vector<std::string>>> files;  // each with its alternatives
  std::string unet_class;            // unet/config.json's _class_name
};

// The pipeline files both diffusers layouts share (model_index.json, tokenizer, text encoder, UNet, VAE,
// scheduler), each entry with its alternatives (plain, fp16 variant, sharded).
std::vector<std::pair<std::string, std::vector<std::string>>> pipeline_files() {
  return {
      {"model_index.json", {"model_index.json"}},
      {"scheduler/scheduler_config.json", {"scheduler/scheduler_config.json"}},
      {"tokenizer/vocab.json", {"tokenizer/vocab.json"}},
      {"tokenizer/merges.txt", {"tokenizer/merges.txt"}},
      {"text_encoder/config.json", {"text_encoder/config.json"}},
      {"text_encoder/model.safetensors",
       {"text_encoder/model.safetensors", "text_encoder/model.fp16.safetensors", "text_encoder/model.safetensors.index.json",
        "text_encoder/model.fp16.safetensors.index.json"}},
      {"unet/config.json", {"unet/config.json"}},
      {"unet/diffusion_pytorch_model.safetensors",
       {"unet/diffusion_pytorch_model.safetensors", "unet/diffusion_pytorch_model.fp16.safetensors",
        "unet/diffusion_pytorch_model.safetensors.index.json", "unet/diffusion_pytorch_model.fp16.safetensors.index.json"}},
      {"vae/config.json", {"vae/config.json"}},
      {"vae/diffusion_pytorch_model.safetensors",
       {"vae/diffusion_pytorch_model.safetensors", "vae/diffusion_pytorch_model.fp16.safetensors"}},
  };
}

const ModelKind& t2v_kind() {
  static const ModelKind k{
      "text-to-video model", "--model", "ANICLIPART_MODEL",
      {"ali-vilab/text-to-video-ms-1.7b", "damo-vilab/text-to-video-ms-1.7b"},
      "How to get the weights: the animate command needs a ModelScope text-to-video pipeline in the diffusers "
      "layout (model_index.json, tokenizer/, text_encoder/, unet/, vae/, scheduler/), e.g. the Hugging Face "
      "repository ali-vilab/text-to-video-ms-1.7b (formerly damo-vilab/text-to-video-ms-1.7b; licence CC-BY-NC-4.0: "
      "non-commercial use only). Download it with `huggingface-cli download ali-vilab/text-to-video-ms-1.7b` (it lands "
      "in the standard Hugging Face cache) or into a folder of your choice, then pass --model DIR or --model "
      "ali-vilab/text-to-video-ms-1.7b, or set ANICLIPART_MODEL. Nothing is downloaded by aniclipart itself.",
      pipeline_files(), "UNet3DConditionModel"};
  return k;
}

const ModelKind& image_kind() {
  static const ModelKind k{
      "Stable Diffusion 1.x model", "--image-model", "ANICLIPART_IMAGE_MODEL",
      {"stable-diffusion-v1-5/stable-diffusion-v1-5", "runwayml/stable-diffusion-v1-5"},
      "How to get the weights: --loss image-sds needs a Stable Diffusion 1.x pipeline in the diffusers layout "
      "(model_index.json, tokenizer/, text_encoder/, unet/, vae/, scheduler/), e.g. the Hugging Face repository "
      "stable-diffusion-v1-5/stable-diffusion-v1-5 (formerly runwayml/stable-diffusion-v1-5; licence CreativeML "
      "OpenRAIL-M: read its use restrictions before you accept it). Download it with `huggingface-cli download "
      "stable-diffusion-v1-5/stable-diffusion-v1-5 --exclude '*.ckpt' '*.bin'` (or only the fp16 variant with "
      "--include '*fp16.safetensors' '*.json' '*.txt'), then pass --image-model DIR or the id, or set "
      "ANICLIPART_IMAGE_MODEL. Nothing is downloaded by aniclipart itself.",
      pipeline_files(), "UNet2DConditionModel"};
  return k;
}

// Finds the model of `kind` for `spec` (a folder or Hugging Face id; empty: $ENV, then kind.repos in the
// cache) and checks that every file is there. One error names what is missing, where it looked and how
// to get the weights.
std::string require_model(const std::string& spec, const ModelKind& kind) {
  std::vector<std::string> looked;
  std::vector<std::string> candidates;
  const char* env = std::getenv(kind.env.c_str());
  if (!spec.empty()) {
    candidates.push_back(spec);
  } else if (env && *env) {
    candidates.push_back(env);
  } else {
    looked.push_back(kind.option + " (not given)");
    looked.push_back("$" + kind.env + " (not set)");
    candidates = kind.repos;
  }
  std::string found, how, first_error;
  for (const auto& c : candidates) {
    std::error_code dir_ec;
    if (fs::is_directory(c, dir_ec)) {  // a folder: list what it lacks below
      looked.push_back(c);
      found = c;
      how = spec.empty() ? "$" + kind.env : "directory";
      break;
    }
    try {
      const models::ResolvedModel m = models::resolve_model(c);
      for (const auto& s : m.searched) looked.push_back(s);
      found = m.root;
      how = m.how;
      break;
    } catch (const Error& e) {
      const std::string what = e.what();
      if (first_error.empty() && what.find("model not found") == std::string::npos) first_error = what;
      looked.push_back((spec.empty() && env && *env ? "$" + kind.env + " = " : std::string()) + c +
                       " (as a directory, then as a Hugging Face repo id in the cache)");
    }
  }
  auto where = [&] {
    std::string s = "Looked at:";
    for (const auto& l : looked) s += "\n  " + l;
    std::string cache;
    if (const char* h = std::getenv("HF_HUB_CACHE")) cache = h;
    else if (const char* h2 = std::getenv("HF_HOME")) cache = std::string(h2) + "/hub";
    else if (const char* x = std::getenv("XDG_CACHE_HOME")) cache = std::string(x) + "/huggingface/hub";
    else if (const char* home = std::getenv("HOME")) cache = std::string(home) + "/.cache/huggingface/hub";
    if (!cache.empty()) s += "\n  (the Hugging Face cache searched: " + cache + ")";
    return s;
  };
  if (found.empty())
    throw input_error(spec.empty() ? (env && *env ? std::string(env) : kind.option) : spec,
                      str_cat("no ", kind.what, " found", first_error.empty() ? "" : " (" + first_error + ")", ".\n",
                              where(), "\n", kind.obtain));
  std::vector<std::string> missing;
  for (const auto& [name, alternatives] : kind.files) {
    bool ok = false;
    for (const auto& a : alternatives) ok = ok || exists_file(fs::path(found) / a);
    if (!ok) missing.push_back(name);
  }
  if (!missing.empty()) {
    std::string list;
    for (const auto& m : missing) list += "\n  " + m;
    throw input_error(found, str_cat("incomplete ", kind.what, " (", how, "): missing ", missing.size(), " file(s):",
                                     list, "\n", where(), "\n", kind.obtain));
  }
  const std::string unet_config = (fs::path(found) / "unet" / "config.json").string();
  const std::string unet_class = models::config_class_name(unet_config);
  if (!unet_class.empty() && unet_class != kind.unet_class)
    throw input_error(unet_config, str_cat("this folder's UNet is a ", unet_class, ", but ", kind.option, " needs a ",
                                           kind.what, " (", kind.unet_class, ")\n", kind.obtain));
  return found;
}

}  // namespace

std::string require_t2v_model(const std::string& spec) { return require_model(spec, t2v_kind()); }

std::string require_image_model(const std::string& spec) { return require_model(spec, image_kind()); }

std::string output_name(const std::string& f) {
  switch (anim::parse_export_format(f)) {
    case anim::ExportFormat::Gif: return "animation.gif";
    case anim::ExportFormat::Mp4: return "animation.mp4";
    case anim::ExportFormat::Webp: return "animation.webp";
    case anim::ExportFormat::PngSequence: return "frames/";
    case anim::ExportFormat::SpriteSheet: return "animation_sprite.png";
    case anim::ExportFormat::AnimatedSvg: return "animation.svg";
    case anim::ExportFormat::FrameSvgs: return "svg_frames/";
    case anim::ExportFormat::Lottie: return "animation.lottie.json";
    case anim::ExportFormat::DotLottie: return "animation.lottie";
    case anim::ExportFormat::Html: return "animation.html";
  }
  return "animation." + f;
}

namespace {

c10::Device run_device(const AnimateOptions& o) {
  return o.device == "cuda" ? c10::Device(c10::kCUDA) : c10::Device(c10::kCPU);
}

// --device cuda needs a LibTorch with CUDA and a visible GPU: say so before anything is written.
void require_device(const AnimateOptions& o) {
  if (o.device == "cuda" && !at::hasCUDA())
    throw usage_error(
        "--device cuda: no CUDA device is available (this build's LibTorch has no CUDA support, or no GPU is "
        "visible); use --device cpu, or build against a LibTorch with CUDA (README, build options)");
}

at::ScalarType run_dtype(const AnimateOptions& o) {
  const std::string d = effective_dtype(o);
  return d == "float16" ? at::kHalf : d == "bfloat16" ? at::kBFloat16 : at::kFloat;
}

}  // namespace

// Loaded pipelines, keyed by what loading depends on (kind, folder, variant, device, dtype).
struct GuidanceCache::Impl {
  std::map<std::string, std::shared_ptr<models::TextToVideoPipeline>> t2v;
  std::map<std::string, std::shared_ptr<models::TextToImagePipeline>> t2i;
};

GuidanceCache::GuidanceCache() : impl_(std::make_unique<Impl>()) {}
GuidanceCache::~GuidanceCache() = default;

namespace {

std::string model_key(const std::string& dir, const AnimateOptions& o) {
  return str_cat(dir, "|", o.variant, "|", o.device, "|", effective_dtype(o));
}

// The pipeline in `dir`: from the cache when it holds it (a copy that shares the weights), else loaded (and
// kept when there is a cache).
template <typename Pipeline>
Pipeline cached_pipeline(std::map<std::string, std::shared_ptr<Pipeline>>* cache, const std::string& dir,
                         const AnimateOptions& o, const models::ModelOptions& mo) {
  std::shared_ptr<Pipeline> p = cache ? (*cache)[model_key(dir, o)] : nullptr;
  if (!p) {
    p = std::make_shared<Pipeline>(Pipeline::load(dir, mo, o.variant));
    if (cache) (*cache)[model_key(dir, o)] = p;
  }
  return *p;
}

// The guidance function of an SDS loss (video or image): its step's loss, timestep and gradient norm.
template <typename SDS>
GuidanceFn sds_guidance(std::shared_ptr<SDS> sds, at::Tensor pick = {}) {
  return [sds, pick](const at::Tensor& frames, at::Generator gen) {
    const guidance::SDSStep s = sds->step(pick.defined() ? frames.index_select(0, pick.to(frames.device())) : frames, gen);
    GuidanceTerms t;
    t.loss = s.loss;
    t.t = s.t;
    t.grad_norm = s.grad_norm;
    return t;
  };
}

GuidanceFn make_guidance(const AnimateOptions& o, GuidanceCache::Impl* cache) {
  models::ModelOptions mo;
  mo.device = run_device(o);
  mo.dtype = run_dtype(o);
  if (o.loss == LossKind::XCLIP) {
    auto loss = std::make_shared<guidance::XCLIPLoss>(guidance::XCLIPLoss::load(o.xclip_model, o.prompt, mo));
    const bool augment = o.augment;
    return [loss, augment](const at::Tensor& frames, at::Generator gen) {
      at::Tensor x = frames;
      if (augment) {
        const guidance::AugmentParams p = guidance::sample_augment(frames.size(1), frames.size(2), gen);
        x = guidance::apply_augment(frames.permute({0, 3, 1, 2}), p).permute({0, 2, 3, 1});
      }
      GuidanceTerms t;
      t.loss = loss->loss(x);
      return t;
    };
  }
  if (o.loss == LossKind::ImageSDS) {
    models::TextToImagePipeline pipe =
        cached_pipeline(cache ? &cache->t2i : nullptr, require_image_model(o.image_model), o, mo);
    guidance::ImageSDSOptions io;
    io.guidance_scale = o.guidance_scale;
    io.t_min = o.t_min;
    io.t_max = o.t_max;
    io.image_size = o.image_sds_size;
    io.augment = o.augment;
    auto sds = std::make_shared<guidance::ImageSDS>(std::move(pipe), o.prompt, io, o.negative_prompt, cache == nullptr);
    // "poses": the first frame of each unique pose. The loop schedule repeats every pose over several
    // frames; for a per-image loss the copies are the same image, so they would only add noise draws
    // (and cost) while their gradients reach the same pose. "all": every frame, as the video loss sees them.
    at::Tensor pick;
    if (o.image_sds_frames == "poses") {
      const motion::LoopSchedule sched = motion::loop_schedule(o.frames, o.loop_count);
      std::vector<int64_t> first(static_cast<size_t>(sched.num_poses), -1);
      for (int64_t f = 0; f < sched.num_frames; ++f)
        if (first[sched.frame_pose[f]] < 0) first[sched.frame_pose[f]] = f;
      pick = at::tensor(first, at::kLong);
    }
    return sds_guidance(sds, pick);
  }
  models::TextToVideoPipeline pipe = cached_pipeline(cache ? &cache->t2v : nullptr, require_t2v_model(o.model), o, mo);
  guidance::SDSOptions so;
  so.guidance_scale = o.guidance_scale;
  so.t_min = o.t_min;
  so.t_max = o.t_max;
  so.augment = o.augment;
  so.same_noise_for_frames = o.same_noise_for_frames;
  // With a cache the text encoder stays loaded for the next run's prompt.
  auto sds = std::make_shared<guidance::VideoSDS>(std::move(pipe), o.prompt, so, o.negative_prompt, cache == nullptr);
  return sds_guidance(sds);
}

// Rigs the input (or reads a given rig.json) and returns the rig document.
std::string make_rig_json(const AnimateOptions& o) {
  const RigInputs& a = o.rig;
  if (!a.rig.empty()) {
    const std::string text = core::read_file(a.rig);
    anim::rigged_from_json(text, a.rig);  // validates (and needs its scene_svg)
    return text;
  }
  rig::RigInputOptions ro;
  ro.keypoints = a.keypoints, ro.pose = a.pose, ro.skeleton = a.skeleton, ro.layers = a.layers;
  ro.rho = a.rho, ro.min_angle = a.min_angle, ro.max_area = a.max_area, ro.canvas = a.canvas;
  ro.rig_template = rig::rig_template_from_name(a.rig_template);
  ro.subdivide = a.subdivide;  // ignored for a PNG (bitmap clipart: rigged from its alpha, one layer)
  const rig::RiggedInput in = rig::rig_input_file(o.input, ro);
  return rig::rig_to_json(in.rig, in.scene_svg);
}

void write_exports(const anim::Animation& a, const fs::path& dir, const std::vector<std::string>& formats,
                   std::vector<std::string>* written) {
  const anim::BakedAnimation pb = anim::bake(a, join(dir, "anim.json"));
  for (const auto& f : formats) {
    const anim::ExportFormat format = anim::parse_export_format(f);
    if (rig::is_bitmap_rig(pb.rigged.rig) && anim::is_vector_format(format)) {
      std::fprintf(stderr, "animate: skipping %s: a bitmap (PNG) clipart has no vector paths\n", f.c_str());
      continue;
    }
    const std::string name = output_name(f);
    fs::path path = dir / name;
    if (name.back() == '/') fs::create_directories(path);
    const std::vector<std::string> files = anim::export_animation(pb, path.string(), format, anim::ExportOptions{});
    if (written) written->insert(written->end(), files.begin(), files.end());
  }
}

void write_preview(const anim::Animation& a, const fs::path& dir, int64_t step) {
  fs::create_directories(dir / "previews");
  char name[64];
  std::snprintf(name, sizeof name, "step_%04lld.gif", static_cast<long long>(step));
  anim::export_animation(anim::bake(a, "preview"), join(dir / "previews", name), anim::ExportFormat::Gif,
                         anim::ExportOptions{});
}

RunResult optimise_folder(const fs::path& dir, const RunControl& control) {
  const std::string config_path = join(dir, "config.json"), rig_path = join(dir, "rig.json");
  const std::string config_text = core::read_file(config_path);
  const AnimateOptions o = options_from_json(config_text, config_path);
  validate_options(o);
  require_device(o);
  const anim::RiggedClipart rigged = anim::rigged_from_json(core::read_file(rig_path), rig_path);
  const AnimateProblem problem = make_problem(rigged, o, rig_path);
  AnimationOptimizer opt(problem, o);
  if (exists_file(dir / "checkpoint.json")) opt.load_checkpoint(dir.string());
  RunResult res;
  auto say = [&](const std::string& s) {
    if (control.progress) std::fprintf(stderr, "animate: %s\n", s.c_str());
  };
  const auto done_outputs = [&] {
    const anim::Animation a = opt.animation(config_text);
    const std::string anim_path = join(dir, "anim.json");
    anim::write_animation(anim_path, a);
    res.outputs.push_back(anim_path);
    write_exports(a, dir, o.formats, &res.outputs);
  };
  if (opt.next_step() < o.steps && (control.stop_after < 0 || opt.next_step() < control.stop_after)) {
    GuidanceFn guidance = control.guidance_factory ? control.guidance_factory(o)
                          : control.models        ? control.models->make(o)
                                                  : make_guidance(o, nullptr);
    std::optional<InterruptGuard> guard;
    if (control.handle_signals) guard.emplace();
    std::unique_ptr<core::Progress> bar;
    if (control.progress) {
      if (opt.next_step() > 0) say(str_cat("resuming at step ", opt.next_step(), " of ", o.steps));
      bar = std::make_unique<core::Progress>("animate", static_cast<long>(o.steps));
    }
    while (opt.next_step() < o.steps) {
      if (control.stop_after >= 0 && opt.next_step() >= control.stop_after) break;
      const StepReport r = opt.step(guidance);
      if (control.on_step) control.on_step(r, opt);
      const int64_t done = opt.next_step();
      if (bar) {
        std::vector<std::pair<std::string, double>> vals{{"loss", r.loss}, {"sds", r.guidance}};
        if (o.skeleton) vals.emplace_back("skel", r.skeleton);
        if (r.t >= 0) vals.emplace_back("t", static_cast<double>(r.t));
        vals.emplace_back("lr", r.lr);
        bar->update(static_cast<long>(done), vals);
      }
      if (o.checkpoint_every > 0 && done % o.checkpoint_every == 0 && done < o.steps) opt.save_checkpoint(dir.string());
      if (o.preview_every > 0 && done % o.preview_every == 0 && done < o.steps) {
        write_preview(opt.animation(config_text), dir, done);
      }
      if (g_stop_signal != 0 || (control.should_stop && control.should_stop())) {
        if (bar) bar->finish();
        opt.save_checkpoint(dir.string());
        anim::write_animation(join(dir, "anim.json"), opt.animation(config_text));
        say(str_cat("interrupted after step ", done, " of ", o.steps, "; checkpoint written to ", dir.string(),
                    ". Continue with: aniclipart animate --resume ", dir.string()));
        res.steps_done = done;
        res.interrupted = true;
        return res;
      }
    }
    if (bar) bar->finish();
  }
  opt.save_checkpoint(dir.string());
  res.steps_done = opt.next_step();
  if (opt.next_step() < o.steps) {
    anim::write_animation(join(dir, "anim.json"), opt.animation(config_text));
    say(str_cat("stopped after step ", res.steps_done, " of ", o.steps, " (--stop-after); continue with: aniclipart animate --resume ",
                dir.string()));
    return res;
  }
  done_outputs();
  res.complete = true;
  say(str_cat("done: ", res.steps_done, " steps; wrote ", res.outputs.size(), " file(s) to ", dir.string()));
  return res;
}

}  // namespace

GuidanceFn GuidanceCache::make(const AnimateOptions& options) { return make_guidance(options, impl_.get()); }

RunResult start_run(const AnimateOptions& options, const std::string& out_dir, const RunControl& control) {
  validate_options(options);
  require_device(options);
  const fs::path dir(out_dir);
  if (exists_file(dir / "checkpoint.json"))
    throw usage_error(str_cat(out_dir, " already holds a run (checkpoint.json); continue it with --resume ", out_dir,
                              " or choose another output folder"));
  // Check the model before the (slow) rigging so a missing model fails fast.
  if (!control.guidance_factory && options.loss == LossKind::VideoSDS) require_t2v_model(options.model);
  if (!control.guidance_factory && options.loss == LossKind::ImageSDS) require_image_model(options.image_model);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw input_error(out_dir, "cannot create the output folder: " + ec.message());
  const std::string rig_json = make_rig_json(options);
  core::write_file_atomic(join(dir, "rig.json"), rig_json);
  // Absolute input paths, so that --resume works from any working directory (a Hugging Face repo id
  // stays as it is).
  AnimateOptions stored = options;
  auto absolute = [](std::string& path) {
    std::error_code e;
    if (!path.empty() && path != "auto" && fs::exists(path, e)) path = fs::absolute(path, e).lexically_normal().string();
  };
  for (std::string* p : {&stored.input, &stored.model, &stored.xclip_model, &stored.image_model, &stored.rig.rig, &stored.rig.keypoints,
                         &stored.rig.pose, &stored.rig.skeleton, &stored.rig.layers})
    absolute(*p);
  core::write_file_atomic(join(dir, "config.json"), options_to_json(stored));
  return optimise_folder(dir, control);
}

RunResult resume_run(const std::string& out_dir, const RunControl& control) {
  const fs::path dir(out_dir);
  for (const char* f : {"config.json", "rig.json"})
    if (!exists_file(dir / f)) throw input_error(join(dir, f), "missing: not an animate run folder (nothing to resume)");
  return optimise_folder(dir, control);
}

}  // namespace aniclipart::animate
