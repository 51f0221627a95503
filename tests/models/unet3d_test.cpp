#include "aniclipart/models/unet3d/unet3d.h"

#include <ATen/ATen.h>
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "aniclipart/core/error.h"
#include "aniclipart/models/io/safetensors.h"
#include "aniclipart/models/io/weights.h"
#include "models/parity_util.h"
#include "test_paths.h"

namespace m = aniclipart::models;
using aniclipart::test::shared_path;

namespace {

const std::string kTinyUnet = "fixtures/tiny-t2v/unet";

double run_unet_case(m::UNet3DConditionModel unet, const std::string& fixture, const std::string& expected_key) {
  const auto data = m::safetensors_load_all(shared_path("fixtures/parity/" + fixture));
  at::NoGradGuard no_grad;
  at::Tensor out = unet->forward(data.at("sample"), data.at("timestep"), data.at("encoder_hidden_states"));
  const at::Tensor& expected = data.at(expected_key);
  EXPECT_EQ(out.sizes(), expected.sizes());
  EXPECT_EQ(out.scalar_type(), at::kFloat);
  const double rel = aniclipart::test::rel_l2(out, expected);
  const double max_abs = aniclipart::test::max_abs(out, expected);
  std::cout << "[parity] " << fixture << " " << expected_key << ": rel-L2 " << rel << ", max-abs " << max_abs << "\n";
  EXPECT_LE(max_abs, 1e-4);
  return rel;
}

}  // namespace

TEST(UNet3DConfig, parses_tiny_and_real_configs) {
  const auto tiny = m::UNet3DConfig::from_file(shared_path(kTinyUnet + "/config.json"));
  EXPECT_EQ(tiny.block_out_channels, (std::vector<int64_t>{16, 32, 32, 32}));
  EXPECT_EQ(tiny.layers_per_block, 1);
  EXPECT_EQ(tiny.norm_num_groups, 8);
  EXPECT_EQ(tiny.cross_attention_dim, 32);
  EXPECT_EQ(tiny.attention_head_dim, (std::vector<int64_t>{4, 4, 4, 4}));
  const auto real = m::UNet3DConfig::from_file(
      shared_path("fixtures/manifests/real_configs/text-to-video-ms-1.7b/unet/config.json"));
  EXPECT_EQ(real.block_out_channels, (std::vector<int64_t>{320, 640, 1280, 1280}));
  EXPECT_EQ(real.downsample_padding, 1);  // absent from the real file: diffusers' default
  EXPECT_EQ(real.time_embed_dim(), 1280);
}

TEST(UNet3DConfig, rejects_unsupported_settings) {
  EXPECT_THROW(m::UNet3DConfig::from_json(R"({"num_attention_heads": 8})"), aniclipart::Error);
  EXPECT_THROW(m::UNet3DConfig::from_json(R"({"down_block_types": ["X","X","X","X"]})"), aniclipart::Error);
  EXPECT_THROW(m::UNet3DConfig::from_json(R"({"block_out_channels": [320, 640]})"), aniclipart::Error);
  EXPECT_THROW(m::UNet3DConfig::from_json("{not json"), aniclipart::Error);
  EXPECT_THROW(m::UNet3DConfig::from_json(R"({"_class_name": "UNet2DConditionModel"})"), aniclipart::Error);
}

TEST(UNet3DConditionModel, real_config_keys_equal_the_manifest_exactly) {
  const auto config = m::UNet3DConfig::from_file(
      shared_path("fixtures/manifests/real_configs/text-to-video-ms-1.7b/unet/config.json"));
  m::UNet3DConditionModel unet(config, at::TensorOptions().device(at::kMeta));  // shape-only: nothing allocated
  const auto manifest = aniclipart::test::read_manifest_tsv(shared_path("fixtures/manifests/t2v_unet.tsv"));
  const auto keys = m::module_key_shapes(*unet);
  const auto diff = aniclipart::test::compare_keys(keys, manifest);
  EXPECT_TRUE(diff.empty()) << diff;
  ASSERT_EQ(keys.size(), 1480u);
  int64_t params = 0;
  for (const auto& [k, shape] : keys) {
    int64_t n = 1;
    for (int64_t s : shape) n *= s;
    params += n;
  }
  EXPECT_EQ(params, 1411233860);
  // Same order as the reference state_dict, too.
  for (size_t i = 0; i < keys.size() && i < manifest.size(); ++i) ASSERT_EQ(keys[i].first, manifest[i].first) << i;
}

TEST(UNet3DConditionModel, tiny_checkpoint_loads_strictly) {
  m::UNet3DConditionModel unet = m::load_unet3d(shared_path(kTinyUnet));
  EXPECT_EQ(m::module_key_shapes(*unet).size(), 950u);
}

TEST(UNet3DConditionModel, parity_case_a_square_single_timestep) {
  m::UNet3DConditionModel unet = m::load_unet3d(shared_path(kTinyUnet));
  EXPECT_LE(run_unet_case(unet, "unet_a.safetensors", "expected"), 1e-5);
}

TEST(UNet3DConditionModel, parity_case_b_nonsquare_batch2_per_sample_timesteps) {
  m::UNet3DConditionModel unet = m::load_unet3d(shared_path(kTinyUnet));
  EXPECT_LE(run_unet_case(unet, "unet_b.safetensors", "expected"), 1e-5);
}

TEST(UNet3DConditionModel, parity_fp16_weight_file) {
  m::UNet3DConditionModel unet = m::load_unet3d(shared_path(kTinyUnet), {}, "fp16");
  EXPECT_LE(run_unet_case(unet, "unet_a.safetensors", "expected_fp16_weights"), 1e-5);
}

TEST(UNet3DConditionModel, timestep_forms_agree_and_output_keeps_shape) {
  m::UNet3DConditionModel unet = m::load_unet3d(shared_path(kTinyUnet));
  at::NoGradGuard no_grad;
  at::manual_seed(3);
  const at::Tensor x = at::randn({2, 4, 3, 8, 8});
  const at::Tensor ctx = at::randn({2, 5, 32});
  const at::Tensor a = unet->forward(x, at::scalar_tensor(250, at::kLong), ctx);
  const at::Tensor b = unet->forward(x, at::full({2}, 250, at::kLong), ctx);
  EXPECT_EQ(a.sizes(), x.sizes());
  EXPECT_TRUE(at::allclose(a, b, 0, 0));
  // Different per-sample timesteps change the output.
  const at::Tensor c = unet->forward(x, at::tensor({250, 900}, at::kLong), ctx);
  EXPECT_TRUE(at::allclose(a[0], c[0], 0, 0));
  EXPECT_FALSE(at::allclose(a[1], c[1], 1e-3, 1e-3));
  EXPECT_THROW(unet->forward(x.select(2, 0), at::scalar_tensor(1, at::kLong), ctx), aniclipart::Error);
  EXPECT_THROW(unet->forward(x, at::tensor({1, 2, 3}, at::kLong), ctx), aniclipart::Error);
}

TEST(UNet3DConditionModel, frames_are_equivariant_when_temporal_layers_are_zeroed) {
  m::UNet3DConditionModel unet = m::load_unet3d(shared_path(kTinyUnet));
  at::NoGradGuard no_grad;
  // Zero the last conv of each TemporalConvLayer and the proj_out of each temporal transformer: every
  // temporal module becomes the identity, so the network acts frame by frame.
  for (auto& item : unet->named_parameters(true)) {
    const std::string& k = item.key();
    const bool temporal_out = (k.find("temp_convs") != std::string::npos && k.find(".conv4.3.") != std::string::npos) ||
                              ((k.find("temp_attentions") != std::string::npos ||
                                k.rfind("transformer_in.", 0) == 0) && k.find(".proj_out.") != std::string::npos);
    if (temporal_out) item.value().zero_();
  }
  at::manual_seed(4);
  const at::Tensor x = at::randn({1, 4, 3, 8, 8});
  const at::Tensor ctx = at::randn({1, 7, 32});
  const at::Tensor t = at::scalar_tensor(400, at::kLong);
  const at::Tensor perm = at::tensor({2, 0, 1}, at::kLong);
  const at::Tensor y = unet->forward(x, t, ctx).index_select(2, perm);
  const at::Tensor y_perm = unet->forward(x.index_select(2, perm), t, ctx);
  EXPECT_TRUE(at::allclose(y, y_perm, 1e-5, 1e-5));
}

TEST(UNet3DConditionModel, bfloat16_parameters_run_and_stay_close_to_float32) {
  // The dtype plumbing of the CUDA fp16/bf16 path (timestep sinusoid in float32 then cast, attention
  // softmax in float32), exercised on the CPU with bfloat16.
  m::ModelOptions bf16;
  bf16.dtype = at::kBFloat16;
  m::UNet3DConditionModel unet = m::load_unet3d(shared_path(kTinyUnet), bf16);
  EXPECT_EQ(unet->conv_in->weight.scalar_type(), at::kBFloat16);
  const auto data = m::safetensors_load_all(shared_path("fixtures/parity/unet_a.safetensors"));
  at::NoGradGuard no_grad;
  const at::Tensor out = unet->forward(data.at("sample").to(at::kBFloat16), data.at("timestep"),
                                       data.at("encoder_hidden_states").to(at::kBFloat16));
  EXPECT_EQ(out.scalar_type(), at::kBFloat16);
  const double rel = aniclipart::test::rel_l2(out, data.at("expected"));
  std::cout << "[precision] unet_a in bfloat16 on CPU: rel-L2 " << rel << "\n";
  EXPECT_LT(rel, 5e-2);
}
