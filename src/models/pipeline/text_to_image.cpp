#include "aniclipart/models/pipeline/text_to_image.h"

#include <ATen/ATen.h>

#include "aniclipart/core/error.h"
#include "aniclipart/models/io/model_resolve.h"

namespace aniclipart::models {

at::Tensor guided_noise_prediction(UNet2DConditionModel& unet, const at::Tensor& x, const at::Tensor& t,
                                   const at::Tensor& cond, const at::Tensor& uncond, double guidance_scale) {
  if (guidance_scale <= 1.0) return unet->forward(x, t, cond);                         // [B, 4, h, w]
  const at::Tensor tt = t.dim() == 1 && t.size(0) == x.size(0) ? at::cat({t, t}) : t;  // per-sample t repeated
  const at::Tensor both = unet->forward(at::cat({x, x}), tt, at::cat({uncond, cond}));  // [2B, 4, h, w]
  auto parts = both.chunk(2);                                                          // ε_u, ε_c
  return parts[0] + guidance_scale * (parts[1] - parts[0]);                            // [B, 4, h, w]
}

TextToImagePipeline TextToImagePipeline::load(const std::string& dir, const ModelOptions& options,
                                              const std::string& variant) {
  require_files(dir, {"tokenizer/vocab.json", "tokenizer/merges.txt", "text_encoder/config.json", "unet/config.json",
                      "vae/config.json", "scheduler/scheduler_config.json"},
                "Stable Diffusion pipeline");
  const std::string unet_class = config_class_name(dir + "/unet/config.json");
  if (!unet_class.empty() && unet_class != "UNet2DConditionModel")
    throw input_error(dir + "/unet/config.json",
                      "the UNet is a " + unet_class + ", not an image UNet2DConditionModel (Stable Diffusion 1.x); "
                      "--image-model needs a Stable Diffusion pipeline folder");
  TextToImagePipeline p;
  p.tokenizer = CLIPTokenizer::load(dir + "/tokenizer");
  p.text_encoder = load_clip_text_model(dir + "/text_encoder", options, variant);
  p.unet = load_unet2d(dir + "/unet", options, variant);
  p.vae = load_autoencoder_kl(dir + "/vae", options, variant);
  p.scheduler = DDIMScheduler(SchedulerConfig::from_file(dir + "/scheduler/scheduler_config.json"));
  return p;
}

at::Tensor TextToImagePipeline::tokenize(const std::vector<std::string>& prompts) const {
  return tokenizer.encode_batch(prompts).input_ids;  // [N, 77]
}

at::Tensor TextToImagePipeline::encode_prompt(const at::Tensor& input_ids) {
  ANICLIPART_CHECK(input_ids.dim() == 2, "input_ids must have shape [N, L], got ", input_ids.sizes());
  const auto& w = unet->conv_in->weight;
  return text_encoder->forward(input_ids).last_hidden_state.to(w.device(), w.scalar_type());  // [N, L, D]
}

at::Tensor TextToImagePipeline::encode_images(const at::Tensor& images, c10::optional<at::Generator> generator) {
  ANICLIPART_CHECK(images.dim() == 4 && images.size(1) == 3, "images must have shape [B, 3, H, W], got ",
                   images.sizes());
  const LatentDistribution post = vae->encode(images);                                    // [B, 4, h, w]
  return (generator ? post.sample(generator) : post.mean) * vae->config.scaling_factor;    // [B, 4, h, w]
}

}  // namespace aniclipart::models
