// Noise schedules (DDPM/DDIM family) and the DDIM sampler, configured from a diffusers
// `scheduler/scheduler_config.json`; t2v-networks.md §5. Arithmetic follows diffusers exactly: betas and
// ᾱ in float32, DDIM scalar coefficients formed in float32 from ᾱ.
#pragma once

#include <ATen/core/Generator.h>
#include <ATen/core/Tensor.h>

#include <string>
#include <vector>

namespace aniclipart::models {

/// The schedule fields of a diffusers DDIMScheduler / DDPMScheduler config; defaults are DDIM's class defaults.
struct SchedulerConfig {
  std::string class_name = "DDIMScheduler";
  int64_t num_train_timesteps = 1000;
  double beta_start = 0.0001;
  double beta_end = 0.02;
  std::string beta_schedule = "linear";  ///< "linear", "scaled_linear", "squaredcos_cap_v2"
  std::vector<double> trained_betas;     ///< overrides beta_schedule when non-empty
  bool clip_sample = true;
  double clip_sample_range = 1.0;
  bool set_alpha_to_one = true;
  int64_t steps_offset = 0;
  std::string prediction_type = "epsilon";  ///< "epsilon", "v_prediction", "sample"
  std::string timestep_spacing = "leading";  ///< "leading", "trailing", "linspace"
  bool rescale_betas_zero_snr = false;

  /// Parses scheduler_config.json text; Error(BadInput) naming `source` for unknown schedules, spacings,
  /// prediction types, or thresholding (not supported).
  static SchedulerConfig from_json(const std::string& json_text, const std::string& source = "scheduler config");
  /// Reads and parses `path`.
  static SchedulerConfig from_file(const std::string& path);
};

/// betas [num_train_timesteps] float32 (CPU) as diffusers computes them (linspace in float32, squared for
/// scaled_linear; squaredcos_cap_v2 in double then float32; optional zero-terminal-SNR rescale).
at::Tensor make_betas(const SchedulerConfig& config);

/// One DDIM update.
struct DDIMStepOutput {
  at::Tensor prev_sample;           ///< x_{t−Δ}, shape and dtype of the sample
  at::Tensor pred_original_sample;  ///< x̂₀, same shape
};

/// DDIM (Song et al.) with diffusers' conventions. Also provides the schedule (ᾱ) and add_noise that SDS uses.
class DDIMScheduler {
 public:
  explicit DDIMScheduler(const SchedulerConfig& config);

  const SchedulerConfig& config() const { return config_; }
  /// [T] float32 CPU.
  const at::Tensor& betas() const { return betas_; }
  /// ᾱ_t = Π(1 − β), [T] float32 CPU.
  const at::Tensor& alphas_cumprod() const { return alphas_cumprod_; }
  /// ᾱ used after the last step: 1 when set_alpha_to_one, else ᾱ_0.
  float final_alpha_cumprod() const { return final_alpha_cumprod_; }
  /// The initial noise scale (1 for DDIM).
  double init_noise_sigma() const { return 1.0; }

  /// Chooses `num_inference_steps` timesteps (descending, int64) by the config's timestep_spacing and
  /// steps_offset. 1 ≤ num_inference_steps ≤ T, else Error(Usage).
  void set_timesteps(int64_t num_inference_steps);
  /// [num_inference_steps] int64 CPU, descending; empty before set_timesteps.
  const at::Tensor& timesteps() const { return timesteps_; }
  int64_t num_inference_steps() const { return num_inference_steps_; }

  /// sqrt(ᾱ_t)·x0 + sqrt(1 − ᾱ_t)·noise, computed in x0's dtype on x0's device.
  /// @param x0        [B, ...] clean sample (any float dtype/device)
  /// @param noise     same shape as x0
  /// @param timesteps int64 [B] (or 0-d / [1], broadcast), each in [0, T)
  at::Tensor add_noise(const at::Tensor& x0, const at::Tensor& noise, const at::Tensor& timesteps) const;

  /// One DDIM step from `timestep` to timestep − T/num_inference_steps (set_timesteps first).
  /// @param model_output network output (ε, v or x₀ by prediction_type), shape of sample
  /// @param sample       x_t
  /// @param eta          0 = deterministic DDIM; > 0 adds σ_t·noise drawn from `generator`
  DDIMStepOutput step(const at::Tensor& model_output, int64_t timestep, const at::Tensor& sample, double eta = 0.0,
                      c10::optional<at::Generator> generator = c10::nullopt) const;

 private:
  float alpha_cumprod_at(int64_t t) const;
  SchedulerConfig config_;
  at::Tensor betas_, alphas_cumprod_, timesteps_;
  float final_alpha_cumprod_ = 1.0f;
  int64_t num_inference_steps_ = 0;
};

}  // namespace aniclipart::models
