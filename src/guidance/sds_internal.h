// Pieces both SDS losses (video_sds.cpp, image_sds.cpp) share: drawing noise from the step's generator,
// timing phases, the loss whose latent gradient is exactly g. Private to the guidance module.
#pragma once

#include <ATen/ATen.h>
#include <torch/cuda.h>

#include <chrono>

#include "aniclipart/core/error.h"

namespace aniclipart::guidance::detail {

/// Waits for `d`'s queued work (CUDA); nothing on the CPU.
inline void synchronize(const at::Device& d) {
  if (d.is_cuda()) torch::cuda::synchronize(d.has_index() ? d.index() : -1);
}

/// ε ~ N(0, I) of `sizes`, drawn in float32 from `gen` (on the generator's device), returned on `device`.
inline at::Tensor draw_normal(at::IntArrayRef sizes, const at::Generator& gen, const at::Device& device) {
  const at::Device gd = gen.device();
  ANICLIPART_CHECK(gd.is_cpu() || gd.type() == device.type(), "the generator lives on ", gd.str(),
                   " but the model on ", device.str(), "; pass a CPU generator or one of the model's device");
  return at::randn(sizes, gen, at::TensorOptions().dtype(at::kFloat).device(gd)).to(device);
}

/// t ~ U{t_min … t_max} (inclusive) from `gen`.
inline int64_t draw_timestep(int64_t t_min, int64_t t_max, const at::Generator& gen) {
  return at::randint(t_min, t_max + 1, {1}, gen, at::TensorOptions().dtype(at::kLong).device(gen.device()))
      .item<int64_t>();
}

/// The SDS loss for latents z (in the graph) and the injected gradient g (no graph), same shape:
/// Σ(z − sg(z))·g + 0.5·Σg² — the value 0.5‖g‖² and ∂loss/∂z = g hold exactly in floating point
/// (the same value and gradient as DreamFusion's 0.5·‖z − sg(z − g)‖²). 0-d float32.
inline at::Tensor sds_loss(const at::Tensor& latents, const at::Tensor& g) {
  return ((latents - latents.detach()) * g).sum() + 0.5 * g.square().sum();
}

/// The end of an SDS step: checks that g is finite (Error(Internal) naming `what`, t and the dtype otherwise), then
/// the loss with ∂loss/∂z = g, the timestep and ‖g‖; fills `trace` (VideoSDS's or ImageSDS's: the same fields)
/// when one is given.
template <typename Step, typename Trace>
Step finish_sds_step(const char* what, const at::Tensor& latents, const at::Tensor& noise, const at::Tensor& noisy,
                     const at::Tensor& eps_u, const at::Tensor& eps_c, const at::Tensor& g, int64_t t,
                     at::ScalarType unet_dtype, Trace* trace) {
  if (!at::isfinite(g).all().item<bool>())
    throw Error(ErrorKind::Internal,
                str_cat(what, ": the latent gradient is not finite at t = ", t, " (model dtype ", unet_dtype,
                        "): the VAE encoder or the UNet overflowed; try bfloat16 or float32 weights"));
  Step out;
  out.t = t;
  out.loss = sds_loss(latents, g);  // 0-d float32
  out.grad_norm = g.to(at::kDouble).norm().item<double>();
  if (trace) {
    at::Tensor z = latents;
    if (z.requires_grad()) z.retain_grad();
    trace->latents = z;
    trace->noise = noise;
    trace->noisy_latents = noisy;
    trace->eps_uncond = eps_u;
    trace->eps_cond = eps_c;
    trace->grad = g;
  }
  return out;
}

/// Prepares a pipeline's networks for SDS: weights frozen (only the frames get gradients, so backward neither
/// computes nor stores theirs), eval mode, VAE encoder checkpointing as asked.
template <typename Pipeline>
void freeze_for_sds(Pipeline& p, bool checkpoint_encoder) {
  for (auto& w : p.unet->parameters()) w.requires_grad_(false);
  for (auto& w : p.vae->parameters()) w.requires_grad_(false);
  p.unet->eval();
  p.vae->eval();
  p.vae->set_encoder_checkpointing(checkpoint_encoder);
}

/// Milliseconds between laps, after synchronising the device (only when timing is on).
class PhaseTimer {
 public:
  PhaseTimer(bool on, const at::Device& d) : on_(on), device_(d) { restart(); }
  void restart() {
    if (!on_) return;
    synchronize(device_);
    t0_ = std::chrono::steady_clock::now();
  }
  double lap() {
    if (!on_) return 0;
    synchronize(device_);
    const auto t1 = std::chrono::steady_clock::now();
    const double ms = std::chrono::duration<double, std::milli>(t1 - t0_).count();
    t0_ = t1;
    return ms;
  }

 private:
  bool on_;
  at::Device device_;
  std::chrono::steady_clock::time_point t0_;
};

}  // namespace aniclipart::guidance::detail
