#include "aniclipart/guidance/image_sds.h"

#include <ATen/ATen.h>

#include <cmath>
#include <utility>

#include "aniclipart/core/error.h"
#include "guidance/sds_internal.h"

namespace aniclipart::guidance {

at::Tensor resize_frames(const at::Tensor& frames, int64_t size) {
  ANICLIPART_CHECK(frames.dim() == 4, "frames must have shape [N, C, H, W], got ", frames.sizes());
  ANICLIPART_CHECK(size > 0, "resize size must be positive, got ", size);
  const int64_t h = frames.size(2), w = frames.size(3);
  if (h == size && w == size) return frames;
  const std::vector<int64_t> out{size, size};
  if (h > size || w > size) return at::_upsample_bilinear2d_aa(frames, out, /*align_corners=*/false);
  return at::upsample_bilinear2d(frames, out, /*align_corners=*/false);
}

ImageSDS::ImageSDS(models::TextToImagePipeline pipeline, const std::string& prompt, const ImageSDSOptions& options,
                   const std::string& negative_prompt, bool free_text_encoder)
    : pipeline_(std::move(pipeline)), options_(options) {
  ANICLIPART_CHECK(!pipeline_.text_encoder.is_empty(), "the pipeline has no text encoder (was it freed?)");
  {
    at::NoGradGuard no_grad;
    embeddings_ = pipeline_.encode_prompt(pipeline_.tokenize({negative_prompt, prompt}));  // [2, 77, D]
  }
  if (free_text_encoder) pipeline_.text_encoder = models::CLIPTextModel(nullptr);
  init();
}

ImageSDS::ImageSDS(models::TextToImagePipeline pipeline, const at::Tensor& text_embeddings,
                   const ImageSDSOptions& options)
    : pipeline_(std::move(pipeline)), options_(options) {
  ANICLIPART_CHECK(!pipeline_.unet.is_empty() && !pipeline_.vae.is_empty(), "the pipeline has no UNet or VAE");
  const auto& w = pipeline_.unet->conv_in->weight;
  const int64_t d = pipeline_.unet->config.cross_attention_dim;
  ANICLIPART_CHECK(text_embeddings.dim() == 3 && text_embeddings.size(0) == 2 && text_embeddings.size(2) == d,
                   "text_embeddings must have shape [2, S, ", d, "] = [uncond; cond], got ", text_embeddings.sizes());
  embeddings_ = text_embeddings.detach().to(w.device(), w.scalar_type());
  init();
}

void ImageSDS::init() {
  ANICLIPART_CHECK(!pipeline_.unet.is_empty() && !pipeline_.vae.is_empty(), "the pipeline has no UNet or VAE");
  const int64_t T = pipeline_.scheduler.config().num_train_timesteps;
  if (!(options_.t_min >= 0 && options_.t_min <= options_.t_max && options_.t_max < T))
    throw usage_error(str_cat("image SDS: the timestep range must satisfy 0 <= t_min <= t_max < ", T, ", got [",
                              options_.t_min, ", ", options_.t_max, "]"));
  if (!std::isfinite(options_.guidance_scale) || options_.guidance_scale < 0)
    throw usage_error(str_cat("image SDS: the guidance scale must be finite and >= 0, got ", options_.guidance_scale));
  const int64_t factor = pipeline_.vae->config.downsample_factor();
  if (options_.image_size < factor || options_.image_size % factor != 0)
    throw usage_error(str_cat("--image-sds-size must be a positive multiple of the VAE factor ", factor, ", got ",
                              options_.image_size));
  detail::freeze_for_sds(pipeline_, options_.checkpoint_encoder);
}

double ImageSDS::weight(int64_t t) const {
  const float abar = pipeline_.scheduler.alphas_cumprod()[t].item<float>();
  return static_cast<double>(1.0f - abar);
}

SDSStep ImageSDS::step(const at::Tensor& frames, at::Generator gen, ImageSDSTrace* trace) {
  ANICLIPART_CHECK(frames.dim() == 4 && frames.size(3) == 3, "frames must have shape [N, H, W, 3], got ",
                   frames.sizes());
  ANICLIPART_CHECK(at::isFloatingType(frames.scalar_type()), "frames must be floating point, got ",
                   frames.scalar_type());
  ANICLIPART_CHECK(frames.size(0) > 0, "frames is empty");
  auto& vae = pipeline_.vae;
  auto& unet = pipeline_.unet;
  const at::Device device = unet->conv_in->weight.device();
  const at::ScalarType unet_dtype = unet->conv_in->weight.scalar_type();
  const at::ScalarType vae_dtype = vae->encoder->conv_in->weight.scalar_type();
  const int64_t n = frames.size(0);
  detail::PhaseTimer timer(trace && trace->time_phases, device);

  // 1. [N, H, W, 3] → [N, 3, H, W] float32 on the device; shared augmentation; resize to S × S.
  at::Tensor x = frames.to(device, at::kFloat).permute({0, 3, 1, 2});  // [N, 3, H, W]
  AugmentParams aug = AugmentParams::identity(x.size(2), x.size(3));
  if (options_.augment) {
    aug = sample_augment(x.size(2), x.size(3), gen, options_.augment_options);
    x = apply_augment(x, aug);                                        // [N, 3, H, W]
  }
  x = resize_frames(x, options_.image_size);                          // [N, 3, S, S]
  if (trace) {
    trace->augment = aug;
    trace->resized = x;
    trace->augment_ms = timer.lap();
  }

  // 2. VAE encode with autograd → z [N, 4, S/8, S/8] float32.
  const models::LatentDistribution post = vae->encode((x * 2 - 1).to(vae_dtype));
  at::Tensor z = post.mean;
  if (options_.sample_posterior)
    z = post.mean + post.std() * detail::draw_normal(post.mean.sizes(), gen, device).to(vae_dtype);
  const at::Tensor latents = (z * vae->config.scaling_factor).to(at::kFloat);  // [N, 4, h, w]
  if (trace) trace->encode_ms = timer.lap();

  // 3. One t for the step, ε per frame, z_t; 4. guided ε̂ per frame; 5. g = w(t)(ε̂ − ε).
  const int64_t t = detail::draw_timestep(options_.t_min, options_.t_max, gen);
  const at::Tensor noise = detail::draw_normal(latents.sizes(), gen, device);  // [N, 4, h, w]
  at::Tensor g, eps_u, eps_c, noisy;
  {
    at::NoGradGuard no_grad;
    noisy = pipeline_.scheduler.add_noise(latents.detach(), noise, at::scalar_tensor(t, at::kLong)).to(unet_dtype);
    const double s = options_.guidance_scale;
    const auto t_opts = at::TensorOptions().dtype(at::kLong).device(device);
    const at::Tensor cond = embeddings_.narrow(0, 1, 1).expand({n, -1, -1});
    at::Tensor eps_hat;
    if (s == 1.0) {
      eps_c = unet->forward(noisy, at::full({n}, t, t_opts), cond).to(at::kFloat);
      eps_hat = eps_c;
    } else {
      const at::Tensor uncond = embeddings_.narrow(0, 0, 1).expand({n, -1, -1});
      const auto both = unet->forward(at::cat({noisy, noisy}), at::full({2 * n}, t, t_opts), at::cat({uncond, cond}))
                            .to(at::kFloat)
                            .chunk(2);  // ε_u, ε_c: [N, 4, h, w]
      eps_u = both[0];
      eps_c = both[1];
      eps_hat = eps_u + s * (eps_c - eps_u);
    }
    g = static_cast<float>(weight(t)) * (eps_hat - noise);  // [N, 4, h, w] float32
  }
  if (trace) trace->unet_ms = timer.lap();
  // 6. loss = 0.5·Σ(z − sg(z − g))², written so that ∂loss/∂z = g exactly (detail::sds_loss).
  return detail::finish_sds_step<SDSStep>("image SDS", latents, noise, noisy, eps_u, eps_c, g, t, unet_dtype, trace);
}

}  // namespace aniclipart::guidance
