#include "aniclipart/models/scheduler/ddim.h"

#include <ATen/ATen.h>
#include <gtest/gtest.h>

#include "aniclipart/core/error.h"
#include "aniclipart/models/io/safetensors.h"
#include "models/parity_util.h"
#include "test_paths.h"

namespace m = aniclipart::models;
using aniclipart::test::shared_path;

namespace {
m::SchedulerConfig real_config() {
  return m::SchedulerConfig::from_file(
      shared_path("fixtures/manifests/real_configs/text-to-video-ms-1.7b/scheduler/scheduler_config.json"));
}
std::map<std::string, at::Tensor> fixture() {
  return m::safetensors_load_all(shared_path("fixtures/parity/scheduler.safetensors"));
}
}  // namespace

TEST(SchedulerConfig, reads_the_real_ddim_config) {
  const auto c = real_config();
  EXPECT_EQ(c.beta_schedule, "scaled_linear");
  EXPECT_EQ(c.steps_offset, 1);
  EXPECT_FALSE(c.set_alpha_to_one);
  EXPECT_FALSE(c.clip_sample);
  EXPECT_EQ(c.timestep_spacing, "leading");  // absent: default
  EXPECT_THROW(m::SchedulerConfig::from_json(R"({"beta_schedule": "sigmoid"})"), aniclipart::Error);
  EXPECT_THROW(m::SchedulerConfig::from_json(R"({"thresholding": true})"), aniclipart::Error);
  EXPECT_THROW(m::SchedulerConfig::from_json(R"({"prediction_type": "flow"})"), aniclipart::Error);
}

TEST(DDIMScheduler, betas_and_alphas_cumprod_are_bit_exact) {
  const auto data = fixture();
  m::DDIMScheduler s(real_config());
  EXPECT_TRUE(at::equal(s.betas(), data.at("betas")));
  EXPECT_TRUE(at::equal(s.alphas_cumprod(), data.at("alphas_cumprod")));
  EXPECT_EQ(s.final_alpha_cumprod(), data.at("final_alpha_cumprod").item<float>());
  EXPECT_LE(aniclipart::test::rel_l2(s.alphas_cumprod(), data.at("alphas_cumprod_f64_formula")), 1e-6);
  // t2v-networks.md §5 reference values.
  EXPECT_NEAR(s.alphas_cumprod()[500].item<double>(), 0.27633, 1e-5);
  EXPECT_NEAR(s.alphas_cumprod()[999].item<double>(), 0.004660, 1e-6);
}

TEST(DDIMScheduler, leading_timesteps_match_diffusers) {
  const auto data = fixture();
  m::DDIMScheduler s(real_config());
  for (int n : {2, 25, 50}) {
    s.set_timesteps(n);
    EXPECT_TRUE(at::equal(s.timesteps(), data.at("timesteps_" + std::to_string(n)))) << n;
  }
  EXPECT_THROW(s.set_timesteps(0), aniclipart::Error);
  EXPECT_THROW(s.set_timesteps(1001), aniclipart::Error);
}

TEST(DDIMScheduler, trailing_and_linspace_spacings) {
  auto c = real_config();
  c.timestep_spacing = "trailing";
  m::DDIMScheduler trailing(c);
  trailing.set_timesteps(4);  // np.round(np.arange(1000, 0, -250)) - 1
  EXPECT_TRUE(at::equal(trailing.timesteps(), at::tensor({999, 749, 499, 249}, at::kLong)));
  c.timestep_spacing = "linspace";
  m::DDIMScheduler lin(c);
  lin.set_timesteps(4);  // np.linspace(0, 999, 4).round()[::-1] = 999, 666, 333, 0
  EXPECT_TRUE(at::equal(lin.timesteps(), at::tensor({999, 666, 333, 0}, at::kLong)));
}

TEST(DDIMScheduler, add_noise_parity) {
  const auto data = fixture();
  m::DDIMScheduler s(real_config());
  const at::Tensor out = s.add_noise(data.at("add_noise_x"), data.at("add_noise_noise"), data.at("add_noise_timesteps"));
  const double rel = aniclipart::test::rel_l2(out, data.at("add_noise_expected"));
  std::cout << "[parity] scheduler add_noise: rel-L2 " << rel << ", max-abs "
            << aniclipart::test::max_abs(out, data.at("add_noise_expected")) << "\n";
  EXPECT_LE(rel, 1e-6);
  EXPECT_TRUE(at::allclose(out, data.at("add_noise_expected_ref_f32"), 0, 1e-6));
  EXPECT_THROW(s.add_noise(data.at("add_noise_x"), data.at("add_noise_noise"), at::tensor({0, 1000}, at::kLong)),
               aniclipart::Error);
}

TEST(DDIMScheduler, step_parity_first_and_last) {
  const auto data = fixture();
  m::DDIMScheduler s(real_config());
  s.set_timesteps(25);
  for (const std::string i : {"0", "24"}) {
    const int64_t t = data.at("step" + i + "_timestep").item<int64_t>();
    const auto out = s.step(data.at("step_model_output"), t, data.at("step_sample"));
    const double rel_prev = aniclipart::test::rel_l2(out.prev_sample, data.at("step" + i + "_prev_sample"));
    const double rel_x0 = aniclipart::test::rel_l2(out.pred_original_sample, data.at("step" + i + "_pred_original_sample"));
    std::cout << "[parity] scheduler step" << i << " (t=" << t << "): prev rel-L2 " << rel_prev << ", x0 rel-L2 "
              << rel_x0 << "\n";
    EXPECT_LE(rel_prev, 1e-6);
    EXPECT_LE(rel_x0, 1e-6);
    // In float64 (as the reference did, with float32 coefficients) the result is exact to rounding.
    const auto out64 = s.step(data.at("step_model_output").to(at::kDouble), t, data.at("step_sample").to(at::kDouble));
    EXPECT_LE(aniclipart::test::rel_l2(out64.prev_sample, data.at("step" + i + "_prev_sample")), 1e-12);
  }
}

TEST(DDIMScheduler, v_prediction_inverts_the_forward_process) {
  auto c = real_config();
  c.prediction_type = "v_prediction";
  m::DDIMScheduler s(c);
  s.set_timesteps(10);
  at::manual_seed(1);
  const at::Tensor x0 = at::randn({2, 3}, at::kDouble), eps = at::randn({2, 3}, at::kDouble);
  const int64_t t = s.timesteps()[0].item<int64_t>();
  const double a = s.alphas_cumprod()[t].item<double>();
  const at::Tensor xt = std::sqrt(a) * x0 + std::sqrt(1 - a) * eps;
  const at::Tensor v = std::sqrt(a) * eps - std::sqrt(1 - a) * x0;
  const auto out = s.step(v, t, xt);
  EXPECT_TRUE(at::allclose(out.pred_original_sample, x0, 1e-6, 1e-6));
}

TEST(DDIMScheduler, eta_adds_seeded_noise) {
  m::DDIMScheduler s(real_config());
  s.set_timesteps(25);
  const at::Tensor x = at::ones({1, 4}), e = at::zeros({1, 4});
  at::Generator g1 = at::detail::createCPUGenerator(9), g2 = at::detail::createCPUGenerator(9);
  const auto a = s.step(e, 961, x, 1.0, g1), b = s.step(e, 961, x, 1.0, g2), det = s.step(e, 961, x, 0.0);
  EXPECT_TRUE(at::equal(a.prev_sample, b.prev_sample));
  EXPECT_FALSE(at::allclose(a.prev_sample, det.prev_sample));
}

TEST(make_betas, linear_and_cosine_schedules) {
  m::SchedulerConfig c;
  c.beta_schedule = "linear";
  c.num_train_timesteps = 10;
  const at::Tensor lin = m::make_betas(c);
  EXPECT_NEAR(lin[0].item<double>(), 1e-4, 1e-9);
  EXPECT_NEAR(lin[9].item<double>(), 0.02, 1e-8);
  c.beta_schedule = "squaredcos_cap_v2";
  c.num_train_timesteps = 1000;
  const at::Tensor cosine = m::make_betas(c);
  EXPECT_NEAR(cosine[999].item<double>(), 0.999, 1e-6);  // capped
  EXPECT_GT(cosine[0].item<double>(), 0.0);
  c.beta_schedule = "scaled_linear";
  c.rescale_betas_zero_snr = true;
  const at::Tensor zsnr = m::make_betas(c);
  EXPECT_NEAR(at::cumprod(1 - zsnr, 0)[999].item<double>(), 0.0, 1e-12);  // zero terminal SNR
}
