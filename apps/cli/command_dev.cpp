// `aniclipart dev …`: tools for checking the model port against the reference libraries.
//   dev tokenize --model DIR --prompts prompts.json -o ids.safetensors
//   dev forward  --model DIR --component NAME --inputs in.safetensors -o out.safetensors [--variant fp16]
//   dev keys     --config config.json --component NAME
// Components come from one table (kDevComponents below): adding a network means adding a row.
#include <ATen/ATen.h>
#include <CLI/CLI.hpp>
#include <torch/version.h>

#include <cstdio>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "aniclipart/core/atomic_file.h"
#include "aniclipart/core/error.h"
#include "aniclipart/models/clip/clip_model.h"
#include "aniclipart/models/clip/xclip_model.h"
#include "aniclipart/models/io/model_resolve.h"
#include "aniclipart/models/io/safetensors.h"
#include "aniclipart/models/io/weights.h"
#include "aniclipart/models/pipeline/text_to_video.h"
#include "aniclipart/models/scheduler/ddim.h"
#include "aniclipart/models/text/clip_text_model.h"
#include "aniclipart/models/text/clip_tokenizer.h"
#include "aniclipart/models/unet2d/unet2d.h"
#include "aniclipart/models/unet3d/unet3d.h"
#include "aniclipart/models/vae/autoencoder_kl.h"
#include "commands.h"

namespace aniclipart::cli {
namespace {

using models::ModelOptions;
using Tensors = std::map<std::string, at::Tensor>;
using NamedTensors = std::vector<std::pair<std::string, at::Tensor>>;
using KeyShapes = std::vector<std::pair<std::string, std::vector<int64_t>>>;

/// What a component's forward gets: the resolved model, device/dtype, weights variant, the inputs file.
struct DevContext {
  models::ResolvedModel model;
  ModelOptions options;
  std::string variant;      ///< "" or e.g. "fp16"
  std::string inputs_path;  ///< for error messages
  int64_t steps = 50;       ///< sampling steps (pipeline)
  double guidance = 9.0;    ///< classifier-free guidance scale (pipeline)
};

/// One row per network: name, help, forward (inputs → outputs), keys (config.json → key shapes, built on
/// the meta device so nothing full-size is allocated).
struct DevComponent {
  const char* name;
  const char* help;
  std::function<NamedTensors(const DevContext&, const Tensors&)> forward;
  std::function<KeyShapes(const std::string& config_path)> keys;
};

/// The input `name` of `in`, or Error(BadInput) naming the inputs file and the expected shape.
const at::Tensor& need(const DevContext& ctx, const Tensors& in, const std::string& name, const char* expected) {
  auto it = in.find(name);
  if (it == in.end()) throw input_error(ctx.inputs_path, "missing input tensor '" + name + "' (expected " + expected + ")");
  return it->second;
}

/// Optional input: undefined tensor when absent.
at::Tensor maybe(const Tensors& in, const std::string& name) {
  auto it = in.find(name);
  return it == in.end() ? at::Tensor() : it->second;
}

ModelOptions meta_options() {
  ModelOptions o;
  o.device = at::Device(at::kMeta);
  return o;
}

// ---- text_encoder: CLIPTextModel (T2V pipeline folder: text_encoder/) -------------------------------------
NamedTensors text_encoder_forward(const DevContext& ctx, const Tensors& in) {
  const at::Tensor& ids = need(ctx, in, "input_ids", "int64 [N, 77]");
  if (ids.dim() != 2 || ids.scalar_type() != at::kLong)
    throw input_error(ctx.inputs_path, str_cat("input_ids must be int64 [N, L], got ", c10::toString(ids.scalar_type()),
                                               " ", ids.sizes()));
  models::CLIPTextModel m =
      models::load_clip_text_model(models::component_dir(ctx.model, "text_encoder"), ctx.options, ctx.variant);
  at::NoGradGuard g;
  models::CLIPTextOutput out = m->forward(ids, maybe(in, "attention_mask"));
  return {{"last_hidden_state", out.last_hidden_state}, {"pooler_output", out.pooler_output}};
}

KeyShapes text_encoder_keys(const std::string& config) {
  models::CLIPTextModel m(models::load_clip_text_config(config), meta_options());
  return models::module_key_shapes(*m);
}

// ---- clip / xclip: CLIPModel, XCLIPModel (single model folders, e.g. openai/clip-vit-base-patch32) ----------
NamedTensors clip_forward(const DevContext& ctx, const Tensors& in) {
  const at::Tensor& px = need(ctx, in, "pixel_values", "f32 [N, 3, S, S]");
  const at::Tensor& ids = need(ctx, in, "input_ids", "i64 [T, L]");
  if (px.dim() != 4 || ids.dim() != 2)
    throw input_error(ctx.inputs_path, str_cat("clip needs pixel_values [N, 3, S, S] and input_ids [T, L], got ",
                                               px.sizes(), " and ", ids.sizes()));
  models::CLIPModel m = models::load_clip_model(models::component_dir(ctx.model, "clip"), ctx.options, ctx.variant);
  at::NoGradGuard g;
  const models::CLIPOutput o = m->forward(px.to(ctx.options.device, ctx.options.dtype), ids, maybe(in, "attention_mask"));
  return {{"image_embeds", o.image_embeds}, {"text_embeds", o.text_embeds}, {"logits_per_image", o.logits_per_image}};
}

KeyShapes clip_keys(const std::string& config) {
  models::CLIPModel m(models::load_clip_config(config), meta_options());
  return models::module_key_shapes(*m);
}

NamedTensors xclip_forward(const DevContext& ctx, const Tensors& in) {
  const at::Tensor& px = need(ctx, in, "pixel_values", "f32 [B, T, 3, S, S]");
  const at::Tensor& ids = need(ctx, in, "input_ids", "i64 [K, L]");
  if (px.dim() != 5 || ids.dim() != 2)
    throw input_error(ctx.inputs_path, str_cat("xclip needs pixel_values [B, T, 3, S, S] and input_ids [K, L], got ",
                                               px.sizes(), " and ", ids.sizes()));
  models::XCLIPModel m = models::load_xclip_model(models::component_dir(ctx.model, "xclip"), ctx.options, ctx.variant);
  at::NoGradGuard g;
  const models::XCLIPOutput o = m->forward(px.to(ctx.options.device, ctx.options.dtype), ids, maybe(in, "attention_mask"));
  return {{"video_embeds", o.video_embeds}, {"text_embeds", o.text_embeds}, {"logits_per_video", o.logits_per_video}};
}

KeyShapes xclip_keys(const std::string& config) {
  models::XCLIPModel m(models::load_xclip_config(config), meta_options());
  return models::module_key_shapes(*m);
}

// ---- unet / vae_encode / vae_decode / scheduler / pipeline (T2V pipeline folder) --------------------------
// Floating inputs are cast to the compute dtype and device; outputs are written as float32 by the caller.
at::Tensor to_compute(const DevContext& ctx, const at::Tensor& t) {
  return at::isFloatingType(t.scalar_type()) ? t.to(ctx.options.device, ctx.options.dtype) : t.to(ctx.options.device);
}

const at::Tensor& need_dims(const DevContext& ctx, const Tensors& in, const std::string& name, int64_t dims,
                            const char* expected) {
  const at::Tensor& t = need(ctx, in, name, expected);
  if (t.dim() != dims) throw input_error(ctx.inputs_path, str_cat(name, " must be ", expected, ", got ", t.sizes()));
  return t;
}

// The UNet class comes from unet/config.json's _class_name: UNet3DConditionModel (text-to-video, 5-D
// samples) or UNet2DConditionModel (Stable Diffusion 1.x, 4-D samples).
bool is_unet2d(const std::string& config_path) {
  return models::config_class_name(config_path) == "UNet2DConditionModel";
}

NamedTensors unet_forward(const DevContext& ctx, const Tensors& in) {
  const std::string dir = models::component_dir(ctx.model, "unet");
  const bool image = is_unet2d(dir + "/config.json");
  const at::Tensor& x = image ? need_dims(ctx, in, "sample", 4, "f32 [B, 4, h, w] (UNet2DConditionModel)")
                              : need_dims(ctx, in, "sample", 5, "f32 [B, 4, F, h, w] (UNet3DConditionModel)");
  const at::Tensor& t = need(ctx, in, "timestep", "i64 0-d or [B]");
  const at::Tensor& ctx_states = need_dims(ctx, in, "encoder_hidden_states", 3, "f32 [B, 77, D]");
  at::NoGradGuard g;
  if (image) {
    models::UNet2DConditionModel m = models::load_unet2d(dir, ctx.options, ctx.variant);
    return {{"sample", m->forward(to_compute(ctx, x), t.to(ctx.options.device), to_compute(ctx, ctx_states))}};
  }
  models::UNet3DConditionModel m = models::load_unet3d(dir, ctx.options, ctx.variant);
  return {{"sample", m->forward(to_compute(ctx, x), t.to(ctx.options.device), to_compute(ctx, ctx_states))}};
}

KeyShapes unet_keys(const std::string& config) {
  if (is_unet2d(config)) {
    models::UNet2DConditionModel m(models::UNet2DConfig::from_file(config), meta_options().tensor_options());
    return models::module_key_shapes(*m);
  }
  models::UNet3DConditionModel m(models::UNet3DConfig::from_file(config), meta_options().tensor_options());
  return models::module_key_shapes(*m);
}

NamedTensors vae_encode_forward(const DevContext& ctx, const Tensors& in) {
  const at::Tensor& image = need_dims(ctx, in, "image", 4, "f32 [B, 3, H, W] in [-1, 1]");
  models::AutoencoderKL m = models::load_autoencoder_kl(models::component_dir(ctx.model, "vae"), ctx.options, ctx.variant);
  at::NoGradGuard g;
  const models::LatentDistribution d = m->encode(to_compute(ctx, image));
  return {{"latent_mean", d.mean}, {"latent_logvar", d.logvar}};
}

NamedTensors vae_decode_forward(const DevContext& ctx, const Tensors& in) {
  const at::Tensor& z = need_dims(ctx, in, "decode_input", 4, "f32 [B, 4, h, w]");
  models::AutoencoderKL m = models::load_autoencoder_kl(models::component_dir(ctx.model, "vae"), ctx.options, ctx.variant);
  at::NoGradGuard g;
  return {{"decoded", m->decode(to_compute(ctx, z))}};
}

KeyShapes vae_keys(const std::string& config) {
  models::AutoencoderKL m(models::VAEConfig::from_file(config), meta_options().tensor_options());
  return models::module_key_shapes(*m);
}

NamedTensors scheduler_forward(const DevContext& ctx, const Tensors& in) {
  const models::DDIMScheduler s(models::SchedulerConfig::from_file(
      models::component_dir(ctx.model, "scheduler") + "/scheduler_config.json"));
  NamedTensors out{{"alphas_cumprod", s.alphas_cumprod()}};
  if (in.count("add_noise_x")) {
    const at::Tensor& x = need(ctx, in, "add_noise_x", "f32 [B, ...]");
    const at::Tensor& noise = need(ctx, in, "add_noise_noise", "f32, shape of add_noise_x");
    const at::Tensor& t = need(ctx, in, "add_noise_timesteps", "i64 [B]");
    out.emplace_back("add_noise", s.add_noise(x, noise, t));
  }
  return out;
}

NamedTensors pipeline_forward(const DevContext& ctx, const Tensors& in) {
  const at::Tensor& init = need_dims(ctx, in, "init_latents", 5, "f32 [B, 4, F, h, w]");
  const at::Tensor& ids = need_dims(ctx, in, "prompt_input_ids", 2, "i64 [B, 77]");
  const at::Tensor& neg = need_dims(ctx, in, "negative_input_ids", 2, "i64 [B, 77]");
  models::TextToVideoPipeline p = models::TextToVideoPipeline::load(ctx.model.root, ctx.options, ctx.variant);
  at::NoGradGuard g;
  models::SamplingOptions o;
  o.num_inference_steps = ctx.steps;
  o.guidance_scale = ctx.guidance;
  const at::Tensor latents = p.sample(to_compute(ctx, init), p.encode_prompt(ids), p.encode_prompt(neg), o);
  return {{"final_latents", latents}, {"video", p.decode_latents(latents)}};
}

KeyShapes no_keys(const std::string&) {
  throw usage_error("dev keys: this component has no weights of its own (use unet, vae or text_encoder)");
}

const std::vector<DevComponent>& dev_components() {
  static const std::vector<DevComponent> table = {
      {"text_encoder", "CLIPTextModel: input_ids i64 [N,77] (+ optional attention_mask) -> last_hidden_state, pooler_output",
       text_encoder_forward, text_encoder_keys},
      {"clip", "CLIPModel: pixel_values f32 [N,3,S,S], input_ids i64 [T,L], attention_mask -> image_embeds, text_embeds, "
               "logits_per_image",
       clip_forward, clip_keys},
      {"xclip", "XCLIPModel: pixel_values f32 [B,T,3,S,S], input_ids i64 [K,L], attention_mask -> video_embeds, "
                "text_embeds [B,K,P], logits_per_video",
       xclip_forward, xclip_keys},
      {"unet", "UNet3DConditionModel: sample f32 [B,4,F,h,w], or UNet2DConditionModel (by unet/config.json's _class_name): "
               "sample f32 [B,4,h,w]; timestep i64 0-d or [B], encoder_hidden_states [B,77,D] -> sample",
       unet_forward, unet_keys},
      {"vae", "AutoencoderKL (keys only; forward: vae_encode / vae_decode)", nullptr, vae_keys},
      {"vae_encode", "AutoencoderKL encoder: image f32 [B,3,H,W] in [-1,1] -> latent_mean, latent_logvar",
       vae_encode_forward, vae_keys},
      {"vae_decode", "AutoencoderKL decoder: decode_input f32 [B,4,h,w] -> decoded", vae_decode_forward, vae_keys},
      {"scheduler", "DDIM schedule: [add_noise_x, add_noise_noise, add_noise_timesteps] -> alphas_cumprod, add_noise",
       scheduler_forward, no_keys},
      {"pipeline", "TextToVideoSD: init_latents, prompt_input_ids, negative_input_ids -> final_latents, video "
                   "(--steps, --guidance)",
       pipeline_forward, no_keys},
  };
  return table;
}

const DevComponent& find_component(const std::string& name) {
  std::string names;
  for (const auto& c : dev_components()) {
    if (name == c.name) return c;
    names += std::string(names.empty() ? "" : ", ") + c.name;
  }
  throw usage_error("unknown component '" + name + "' (known: " + names + ")");
}

std::string component_help() {
  std::string s = "network to run:";
  for (const auto& c : dev_components()) s += std::string("\n  ") + c.name + ": " + c.help;
  return s;
}

ModelOptions parse_options(const std::string& device, const std::string& dtype) {
  ModelOptions o;
  if (device == "cpu") {
    o.device = at::kCPU;
  } else if (device.rfind("cuda", 0) == 0) {
    if (!at::hasCUDA()) throw usage_error("--device " + device + ": this build of LibTorch has no CUDA device");
    o.device = at::Device(device);
  } else {
    throw usage_error("--device must be cpu or cuda[:N], got '" + device + "'");
  }
  if (dtype == "float32") o.dtype = at::kFloat;
  else if (dtype == "float16") o.dtype = at::kHalf;
  else if (dtype == "bfloat16") o.dtype = at::kBFloat16;
  else throw usage_error("--dtype must be float32, float16 or bfloat16, got '" + dtype + "'");
#if TORCH_VERSION_MAJOR < 2
  if (o.device.is_cpu() && o.dtype == at::kHalf)
    throw usage_error("--dtype float16 needs --device cuda: LibTorch 1.x has no CPU float16 LayerNorm/GroupNorm "
                      "(use bfloat16 or float32 on the CPU)");
#endif
  return o;
}

std::vector<std::string> read_prompts(const std::string& path) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(core::read_file(path));
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    throw input_error(path, str_cat("not valid JSON: ", e.what()));
  }
  if (!j.is_array()) throw input_error(path, "prompts must be a JSON array of strings");
  std::vector<std::string> prompts;
  for (size_t i = 0; i < j.size(); ++i) {
    if (!j[i].is_string()) throw input_error(path, str_cat("prompts[", i, "] is not a string"));
    prompts.push_back(j[i].get<std::string>());
  }
  return prompts;
}

std::string tokenizer_dir(const models::ResolvedModel& m) {
  return m.is_pipeline ? models::component_dir(m, "tokenizer") : m.root;
}

}  // namespace

void add_dev_commands(CLI::App& app) {
  CLI::App* dev = app.add_subcommand("dev", "developer tools: model parity (forward, tokenize, keys)");
  dev->require_subcommand(1);

  struct Args {
    std::string model, prompts, inputs, output, component, variant, config, device = "cpu", dtype = "float32";
    int64_t max_length = 0;
    int64_t steps = 50;
    double guidance = 9.0;
    bool pad_to_longest = false;
  };
  auto args = std::make_shared<Args>();

  CLI::App* tok = dev->add_subcommand("tokenize", "CLIP tokenizer: prompts.json (array of strings) -> input_ids, attention_mask");
  tok->add_option("--model", args->model, "model directory, HF repo id in the cache, or empty for $ANICLIPART_MODEL");
  tok->add_option("--prompts", args->prompts, "JSON array of prompt strings")->required();
  tok->add_option("-o,--output", args->output, "output .safetensors (input_ids, attention_mask: int64 [N, L])")->required();
  tok->add_option("--max-length", args->max_length, "pad/truncate length (default: the tokenizer's model_max_length)");
  tok->add_flag("--pad-to-longest", args->pad_to_longest, "pad to the longest prompt instead of max length");
  tok->callback([args] {
    const models::ResolvedModel m = models::resolve_model(args->model);
    const models::CLIPTokenizer t = models::CLIPTokenizer::load(tokenizer_dir(m));
    const models::TokenBatch b = t.encode_batch(read_prompts(args->prompts), args->max_length, args->pad_to_longest);
    models::safetensors_write(args->output, {{"input_ids", b.input_ids}, {"attention_mask", b.attention_mask}},
                              {{"model", m.root}});
    std::printf("%s: %lld prompts -> input_ids [%lld, %lld]\n", args->output.c_str(),
                static_cast<long long>(b.input_ids.size(0)), static_cast<long long>(b.input_ids.size(0)),
                static_cast<long long>(b.input_ids.size(1)));
  });

  CLI::App* fwd = dev->add_subcommand("forward", "run one network on tensors from a .safetensors file");
  fwd->add_option("--model", args->model, "model directory, HF repo id in the cache, or empty for $ANICLIPART_MODEL");
  fwd->add_option("--component", args->component, component_help())->required();
  fwd->add_option("--inputs", args->inputs, "input .safetensors")->required();
  fwd->add_option("-o,--output", args->output, "output .safetensors (floating outputs written as float32)")->required();
  fwd->add_option("--variant", args->variant, "weights variant, e.g. fp16 (model.fp16.safetensors)");
  fwd->add_option("--device", args->device, "cpu or cuda[:N]");
  fwd->add_option("--dtype", args->dtype, "float32, float16 or bfloat16 (compute dtype)");
  fwd->add_option("--steps", args->steps, "sampling steps (pipeline)");
  fwd->add_option("--guidance", args->guidance, "classifier-free guidance scale (pipeline)");
  fwd->callback([args] {
    const DevComponent& c = find_component(args->component);
    if (!c.forward) throw usage_error(str_cat("dev forward: component '", c.name, "' has no forward"));
    DevContext ctx{models::resolve_model(args->model), parse_options(args->device, args->dtype), args->variant,
                   args->inputs, args->steps, args->guidance};
    const Tensors in = models::safetensors_load_all(args->inputs);
    NamedTensors out = c.forward(ctx, in);
    for (auto& [name, t] : out) {
      t = t.detach().to(at::kCPU);
      if (at::isFloatingType(t.scalar_type())) t = t.to(at::kFloat);
    }
    models::safetensors_write(args->output, out, {{"component", c.name}, {"model", ctx.model.root}});
    for (const auto& [name, t] : out)
      std::printf("%s\t%s\n", name.c_str(), models::shape_string(t.sizes().vec()).c_str());
  });

  CLI::App* keys = dev->add_subcommand("keys", "print key<TAB>shape of every state-dict tensor of the module built from a config");
  keys->add_option("--config", args->config, "config.json")->required();
  keys->add_option("--component", args->component, component_help())->required();
  keys->callback([args] {
    const DevComponent& c = find_component(args->component);
    if (!c.keys) throw usage_error(str_cat("dev keys: component '", c.name, "' has no keys"));
    std::string out;
    for (const auto& [key, shape] : c.keys(args->config)) out += key + "\t" + models::shape_string(shape) + "\n";
    std::fputs(out.c_str(), stdout);
  });
}

}  // namespace aniclipart::cli
