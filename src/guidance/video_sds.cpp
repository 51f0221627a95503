#include "aniclipart/guidance/video_sds.h"

#include <ATen/ATen.h>

#include <cmath>
#include <utility>

#include "aniclipart/core/error.h"
#include "guidance/sds_internal.h"

namespace aniclipart::guidance {

using detail::draw_normal;
using detail::PhaseTimer;

VideoSDS::VideoSDS(models::TextToVideoPipeline pipeline, const std::string& prompt, const SDSOptions& options,
                   const std::string& negative_prompt, bool free_text_encoder)
    : pipeline_(std::move(pipeline)), options_(options) {
  ANICLIPART_CHECK(!pipeline_.text_encoder.is_empty(), "the pipeline has no text encoder (was it freed?)");
  {
    at::NoGradGuard no_grad;
    const at::Tensor ids = pipeline_.tokenize({negative_prompt, prompt});  // [2, 77]
    embeddings_ = pipeline_.encode_prompt(ids);                             // [2, 77, D]
  }
  if (free_text_encoder) pipeline_.text_encoder = models::CLIPTextModel(nullptr);
  init();
}

VideoSDS::VideoSDS(models::TextToVideoPipeline pipeline, const at::Tensor& text_embeddings, const SDSOptions& options)
    : pipeline_(std::move(pipeline)), options_(options) {
  ANICLIPART_CHECK(!pipeline_.unet.is_empty() && !pipeline_.vae.is_empty(), "the pipeline has no UNet or VAE");
  const auto& w = pipeline_.unet->conv_in->weight;
  ANICLIPART_CHECK(text_embeddings.dim() == 3 && text_embeddings.size(0) == 2 &&
                       text_embeddings.size(2) == pipeline_.unet->config.cross_attention_dim,
                   "text_embeddings must have shape [2, S, ", pipeline_.unet->config.cross_attention_dim,
                   "] = [uncond; cond], got ", text_embeddings.sizes());
  embeddings_ = text_embeddings.detach().to(w.device(), w.scalar_type());
  init();
}

void VideoSDS::init() {
  ANICLIPART_CHECK(!pipeline_.unet.is_empty() && !pipeline_.vae.is_empty(), "the pipeline has no UNet or VAE");
  const int64_t T = pipeline_.scheduler.config().num_train_timesteps;
  ANICLIPART_CHECK(options_.t_min >= 0 && options_.t_min <= options_.t_max && options_.t_max < T,
                   "the timestep range must satisfy 0 <= t_min <= t_max < ", T, ", got [", options_.t_min, ", ",
                   options_.t_max, "]");
  ANICLIPART_CHECK(std::isfinite(options_.guidance_scale), "guidance_scale must be finite, got ",
                   options_.guidance_scale);
  detail::freeze_for_sds(pipeline_, options_.checkpoint_encoder);
}

double VideoSDS::weight(int64_t t) const {
  const float abar = pipeline_.scheduler.alphas_cumprod()[t].item<float>();
  return static_cast<double>(1.0f - abar);
}

SDSStep VideoSDS::step(const at::Tensor& frames, at::Generator gen, SDSTrace* trace) {
  ANICLIPART_CHECK(frames.dim() == 4 && frames.size(3) == 3, "frames must have shape [N, H, W, 3], got ",
                   frames.sizes());
  ANICLIPART_CHECK(at::isFloatingType(frames.scalar_type()), "frames must be floating point, got ",
                   frames.scalar_type());
  auto& vae = pipeline_.vae;
  auto& unet = pipeline_.unet;
  const at::Device device = unet->conv_in->weight.device();
  const at::ScalarType unet_dtype = unet->conv_in->weight.scalar_type();
  const at::ScalarType vae_dtype = vae->encoder->conv_in->weight.scalar_type();
  const int64_t n = frames.size(0), height = frames.size(1), width = frames.size(2);
  const int64_t factor = vae->config.downsample_factor();
  ANICLIPART_CHECK(n > 0, "frames is empty");
  ANICLIPART_CHECK(height % factor == 0 && width % factor == 0, "frame size ", height, " x ", width,
                   " must be a multiple of the VAE factor ", factor);
  PhaseTimer timer(trace && trace->time_phases, device);

  // 1. Frames [N, H, W, 3] → [N, 3, H, W] float32 on the model's device; shared augmentation.
  at::Tensor x = frames.to(device, at::kFloat).permute({0, 3, 1, 2});  // [N, 3, H, W]
  AugmentParams aug = AugmentParams::identity(height, width);
  if (options_.augment) {
    aug = sample_augment(height, width, gen, options_.augment_options);
    x = apply_augment(x, aug);  // [N, 3, H, W]
  }
  if (trace) {
    trace->augment = aug;
    trace->augmented = x;
    trace->augment_ms = timer.lap();
  }

  // 2. VAE encode with autograd: 2x − 1 → posterior (sample or mean) · scaling_factor → [1, 4, N, h, w].
  const models::LatentDistribution post = vae->encode((x * 2 - 1).to(vae_dtype));  // [N, 4, h, w]
  at::Tensor z = post.mean;
  if (options_.sample_posterior) z = post.mean + post.std() * draw_normal(post.mean.sizes(), gen, device).to(vae_dtype);
  const int64_t c = z.size(1), lh = z.size(2), lw = z.size(3);
  const at::Tensor latents = (z * vae->config.scaling_factor)
                                 .to(at::kFloat)
                                 .view({1, n, c, lh, lw})
                                 .permute({0, 2, 1, 3, 4});  // [1, 4, N, h, w] float32
  if (trace) trace->encode_ms = timer.lap();

  // 3. t ~ U{t_min … t_max}; ε ~ N(0, I) (or one frame of noise repeated); z_t = add_noise(z, ε, t).
  const int64_t t = detail::draw_timestep(options_.t_min, options_.t_max, gen);
  const at::Tensor noise = options_.same_noise_for_frames
                               ? draw_normal({1, c, 1, lh, lw}, gen, device).repeat({1, 1, n, 1, 1})
                               : draw_normal({1, c, n, lh, lw}, gen, device);  // [1, 4, N, h, w] float32
  at::Tensor g, eps_u, eps_c, noisy;
  {
    at::NoGradGuard no_grad;
    noisy = pipeline_.scheduler.add_noise(latents.detach(), noise, at::scalar_tensor(t, at::kLong))
                .to(unet_dtype);  // [1, 4, N, h, w]
    // 4. ε prediction with classifier-free guidance: one UNet call on [z_t; z_t] with [uncond; cond]
    //    (s = 1: ε̂ = ε_c exactly, so only the conditional half runs).
    const double s = options_.guidance_scale;
    const auto t_opts = at::TensorOptions().dtype(at::kLong).device(device);
    at::Tensor eps_hat;
    if (s == 1.0) {
      eps_c = unet->forward(noisy, at::full({1}, t, t_opts), embeddings_.narrow(0, 1, 1)).to(at::kFloat);
      eps_hat = eps_c;
    } else {
      const auto both = unet->forward(at::cat({noisy, noisy}), at::full({2}, t, t_opts), embeddings_)
                            .to(at::kFloat)
                            .chunk(2);  // ε_u, ε_c: [1, 4, N, h, w]
      eps_u = both[0];
      eps_c = both[1];
      eps_hat = eps_u + s * (eps_c - eps_u);
    }
    // 5. g = w(t)·(ε̂ − ε), w = 1 − ᾱ_t (float32).
    g = static_cast<float>(weight(t)) * (eps_hat - noise);  // [1, 4, N, h, w] float32
  }
  if (trace) trace->unet_ms = timer.lap();
  // 6. loss = 0.5·Σ(z − sg(z − g))², written so that ∂loss/∂z = g exactly (detail::sds_loss).
  return detail::finish_sds_step<SDSStep>("video SDS", latents, noise, noisy, eps_u, eps_c, g, t, unet_dtype, trace);
}

}  // namespace aniclipart::guidance
