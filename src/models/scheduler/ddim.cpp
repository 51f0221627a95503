#include "aniclipart/models/scheduler/ddim.h"

#include <ATen/ATen.h>
#include <nlohmann/json.hpp>

#include <cmath>

#include "aniclipart/core/atomic_file.h"
#include "aniclipart/core/error.h"
#include "models/config_json.h"

namespace aniclipart::models {

using detail::read_if_present;

namespace {
constexpr double kPi = 3.14159265358979323846;
}  // namespace

SchedulerConfig SchedulerConfig::from_json(const std::string& json_text, const std::string& source) {
  SchedulerConfig c;
  try {
    const nlohmann::json j = nlohmann::json::parse(json_text);
    read_if_present(j, "_class_name", c.class_name);
    read_if_present(j, "num_train_timesteps", c.num_train_timesteps);
    read_if_present(j, "beta_start", c.beta_start);
    read_if_present(j, "beta_end", c.beta_end);
    read_if_present(j, "beta_schedule", c.beta_schedule);
    read_if_present(j, "trained_betas", c.trained_betas);
    read_if_present(j, "clip_sample", c.clip_sample);
    read_if_present(j, "clip_sample_range", c.clip_sample_range);
    read_if_present(j, "set_alpha_to_one", c.set_alpha_to_one);
    read_if_present(j, "steps_offset", c.steps_offset);
    read_if_present(j, "prediction_type", c.prediction_type);
    read_if_present(j, "timestep_spacing", c.timestep_spacing);
    read_if_present(j, "rescale_betas_zero_snr", c.rescale_betas_zero_snr);
    bool thresholding = false;
    read_if_present(j, "thresholding", thresholding);
    if (thresholding) throw input_error(source, "thresholding is not supported");
  } catch (const nlohmann::json::exception& e) {
    throw input_error(source, std::string("malformed scheduler config: ") + e.what());
  }
  if (c.num_train_timesteps < 1) throw input_error(source, "num_train_timesteps must be >= 1");
  if (c.trained_betas.empty() && c.beta_schedule != "linear" && c.beta_schedule != "scaled_linear" &&
      c.beta_schedule != "squaredcos_cap_v2")
    throw input_error(source, "unsupported beta_schedule " + c.beta_schedule);
  if (!c.trained_betas.empty() && static_cast<int64_t>(c.trained_betas.size()) != c.num_train_timesteps)
    throw input_error(source, "trained_betas must have num_train_timesteps entries");
  if (c.prediction_type != "epsilon" && c.prediction_type != "v_prediction" && c.prediction_type != "sample")
    throw input_error(source, "unsupported prediction_type " + c.prediction_type);
  if (c.timestep_spacing != "leading" && c.timestep_spacing != "trailing" && c.timestep_spacing != "linspace")
    throw input_error(source, "unsupported timestep_spacing " + c.timestep_spacing);
  return c;
}

SchedulerConfig SchedulerConfig::from_file(const std::string& path) {
  return from_json(core::read_file(path), path);
}

at::Tensor make_betas(const SchedulerConfig& c) {
  const int64_t n = c.num_train_timesteps;
  const auto f32 = at::TensorOptions().dtype(at::kFloat);
  at::Tensor betas;
  if (!c.trained_betas.empty()) {
    betas = at::tensor(c.trained_betas, at::TensorOptions().dtype(at::kDouble)).to(at::kFloat);
  } else if (c.beta_schedule == "linear") {
    betas = at::linspace(c.beta_start, c.beta_end, n, f32);
  } else if (c.beta_schedule == "scaled_linear") {
    betas = at::linspace(std::sqrt(c.beta_start), std::sqrt(c.beta_end), n, f32).pow(2);
  } else {  // squaredcos_cap_v2 (betas_for_alpha_bar, cosine), computed in double as Python floats
    auto alpha_bar = [](double t) { return std::pow(std::cos((t + 0.008) / 1.008 * kPi / 2), 2); };
    std::vector<double> b(n);
    for (int64_t i = 0; i < n; ++i) {
      const double t1 = static_cast<double>(i) / n, t2 = static_cast<double>(i + 1) / n;
      b[i] = std::min(1 - alpha_bar(t2) / alpha_bar(t1), 0.999);
    }
    betas = at::tensor(b, at::TensorOptions().dtype(at::kDouble)).to(at::kFloat);
  }
  if (c.rescale_betas_zero_snr) {  // Lin et al. 2023, Algorithm 1
    at::Tensor abar_sqrt = at::cumprod(1.0 - betas, 0).sqrt();
    const at::Tensor a0 = abar_sqrt[0].clone(), at_last = abar_sqrt[-1].clone();
    abar_sqrt = (abar_sqrt - at_last) * (a0 / (a0 - at_last));
    const at::Tensor abar = abar_sqrt.pow(2);
    const at::Tensor alphas = at::cat({abar.slice(0, 0, 1), abar.slice(0, 1) / abar.slice(0, 0, -1)});
    betas = 1.0 - alphas;
  }
  return betas;
}

DDIMScheduler::DDIMScheduler(const SchedulerConfig& config) : config_(config) {
  betas_ = make_betas(config_);
  alphas_cumprod_ = at::cumprod(1.0 - betas_, 0);  // float32
  final_alpha_cumprod_ = config_.set_alpha_to_one ? 1.0f : alphas_cumprod_[0].item<float>();
  timesteps_ = at::empty({0}, at::kLong);
}

float DDIMScheduler::alpha_cumprod_at(int64_t t) const {
  ANICLIPART_CHECK(t >= 0 && t < config_.num_train_timesteps, "timestep ", t, " is outside [0, ",
                   config_.num_train_timesteps, ")");
  return alphas_cumprod_.data_ptr<float>()[t];
}

void DDIMScheduler::set_timesteps(int64_t steps) {
  const int64_t T = config_.num_train_timesteps;
  ANICLIPART_CHECK(steps >= 1 && steps <= T, "num_inference_steps must be in [1, ", T, "], got ", steps);
  std::vector<int64_t> ts(steps);
  if (config_.timestep_spacing == "leading") {
    const int64_t ratio = T / steps;
    for (int64_t k = 0; k < steps; ++k) ts[k] = (steps - 1 - k) * ratio + config_.steps_offset;
  } else if (config_.timestep_spacing == "trailing") {
    const double ratio = static_cast<double>(T) / steps;
    for (int64_t k = 0; k < steps; ++k) ts[k] = static_cast<int64_t>(std::nearbyint(T - k * ratio)) - 1;
  } else {  // linspace(0, T−1, steps), rounded half to even, descending
    const double step = steps > 1 ? static_cast<double>(T - 1) / (steps - 1) : 0.0;
    for (int64_t k = 0; k < steps; ++k) ts[steps - 1 - k] = static_cast<int64_t>(std::nearbyint(k * step));
  }
  timesteps_ = at::tensor(ts, at::TensorOptions().dtype(at::kLong));
  num_inference_steps_ = steps;
}

at::Tensor DDIMScheduler::add_noise(const at::Tensor& x0, const at::Tensor& noise, const at::Tensor& timesteps) const {
  ANICLIPART_CHECK(x0.sizes() == noise.sizes(), "noise must have the shape of x0 ", x0.sizes(), ", got ", noise.sizes());
  at::Tensor t = timesteps.to(at::kCPU, at::kLong).reshape({-1});
  ANICLIPART_CHECK(t.numel() == 1 || (x0.dim() > 0 && t.numel() == x0.size(0)),
                   "timesteps must be 0-d, [1] or [B]; got ", timesteps.sizes(), " for x0 ", x0.sizes());
  ANICLIPART_CHECK(t.min().item<int64_t>() >= 0 && t.max().item<int64_t>() < config_.num_train_timesteps,
                   "timesteps must lie in [0, ", config_.num_train_timesteps, ")");
  const at::Tensor abar = alphas_cumprod_.to(x0.scalar_type()).index_select(0, t).to(x0.device());  // [B]
  std::vector<int64_t> shape(x0.dim(), 1);
  shape[0] = t.numel();
  const at::Tensor sqrt_a = abar.pow(0.5).view(shape);                    // [B, 1, …]
  const at::Tensor sqrt_1ma = (1 - abar).pow(0.5).view(shape);            // [B, 1, …]
  return sqrt_a * x0 + sqrt_1ma * noise;                                  // shape of x0
}

DDIMStepOutput DDIMScheduler::step(const at::Tensor& model_output, int64_t timestep, const at::Tensor& sample,
                                   double eta, c10::optional<at::Generator> generator) const {
  ANICLIPART_CHECK(num_inference_steps_ > 0, "call set_timesteps before step");
  ANICLIPART_CHECK(model_output.sizes() == sample.sizes(), "model_output must have the shape of sample ",
                   sample.sizes(), ", got ", model_output.sizes());
  const int64_t prev_t = timestep - config_.num_train_timesteps / num_inference_steps_;
  // Scalar coefficients in float32, as diffusers forms them from the float32 ᾱ table.
  const float a_t = alpha_cumprod_at(timestep);
  const float a_prev = prev_t >= 0 ? alpha_cumprod_at(prev_t) : final_alpha_cumprod_;
  const float b_t = 1.0f - a_t;
  const float sqrt_a = std::sqrt(a_t), sqrt_b = std::sqrt(b_t);
  at::Tensor x0, eps;
  if (config_.prediction_type == "epsilon") {
    x0 = (sample - sqrt_b * model_output) / sqrt_a;
    eps = model_output;
  } else if (config_.prediction_type == "sample") {
    x0 = model_output;
    eps = (sample - sqrt_a * x0) / sqrt_b;
  } else {  // v_prediction
    x0 = sqrt_a * sample - sqrt_b * model_output;
    eps = sqrt_a * model_output + sqrt_b * sample;
  }
  if (config_.clip_sample) x0 = x0.clamp(-config_.clip_sample_range, config_.clip_sample_range);
  const float b_prev = 1.0f - a_prev;
  const float variance = (b_prev / b_t) * (1.0f - a_t / a_prev);
  const float std_dev = static_cast<float>(eta) * std::sqrt(variance);
  const float dir_coef = std::sqrt(1.0f - a_prev - std_dev * std_dev);
  at::Tensor prev = std::sqrt(a_prev) * x0 + dir_coef * eps;
  if (eta > 0) prev = prev + std_dev * at::randn(model_output.sizes(), generator, model_output.options());
  return {prev, x0};
}

}  // namespace aniclipart::models
