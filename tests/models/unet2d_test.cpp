// UNet2DConditionModel (Stable Diffusion 1.x) against the diffusers references in fixtures/parity/sd_unet_*,
// its keys against the real SD 1.5 manifest, and the SD pipeline folder (tokenizer padding, text encoder).
#include "aniclipart/models/unet2d/unet2d.h"

#include <ATen/ATen.h>
#include <gtest/gtest.h>

#include "aniclipart/core/error.h"
#include "aniclipart/models/io/safetensors.h"
#include "aniclipart/models/io/weights.h"
#include "aniclipart/models/pipeline/text_to_image.h"
#include "aniclipart/models/text/clip_text_model.h"
#include "models/parity_util.h"
#include "test_paths.h"

namespace m = aniclipart::models;
using aniclipart::test::shared_path;

namespace {

const std::string kTinySD = "fixtures/tiny-sd";
const std::string kRealConfigs = "fixtures/manifests/real_configs/stable-diffusion-v1-5";

double run_case(m::UNet2DConditionModel unet, const std::string& fixture, const std::string& expected_key) {
  const auto data = m::safetensors_load_all(shared_path("fixtures/parity/" + fixture));
  at::NoGradGuard no_grad;
  const at::Tensor out = unet->forward(data.at("sample"), data.at("timestep"), data.at("encoder_hidden_states"));
  const at::Tensor& expected = data.at(expected_key);
  EXPECT_EQ(out.sizes(), expected.sizes());
  EXPECT_EQ(out.scalar_type(), at::kFloat);
  const double rel = aniclipart::test::rel_l2(out, expected);
  std::cout << "[parity] " << fixture << " " << expected_key << ": rel-L2 " << rel << ", max-abs "
            << aniclipart::test::max_abs(out, expected) << "\n";
  return rel;
}

int64_t parameter_count(const std::vector<std::pair<std::string, std::vector<int64_t>>>& keys) {
  int64_t total = 0;
  for (const auto& [k, shape] : keys) {
    int64_t n = 1;
    for (int64_t s : shape) n *= s;
    total += n;
  }
  return total;
}

}  // namespace

TEST(UNet2DConfig, attention_head_dim_is_the_head_count) {
  const auto tiny = m::UNet2DConfig::from_file(shared_path(kTinySD + "/unet/config.json"));
  EXPECT_EQ(tiny.block_out_channels, (std::vector<int64_t>{16, 32, 32, 32}));
  EXPECT_EQ(tiny.num_heads, (std::vector<int64_t>{4, 4, 4, 4}));
  EXPECT_FALSE(tiny.use_linear_projection);
  const auto real = m::UNet2DConfig::from_file(shared_path(kRealConfigs + "/unet/config.json"));
  EXPECT_EQ(real.num_heads, (std::vector<int64_t>{8, 8, 8, 8}));  // 320 channels = 8 heads of 40
  EXPECT_EQ(real.cross_attention_dim, 768);
  EXPECT_EQ(real.time_embed_dim(), 1280);
  // num_attention_heads wins over attention_head_dim when both are set (diffusers' fallback order).
  EXPECT_EQ(m::UNet2DConfig::from_json(R"({"attention_head_dim": 8, "num_attention_heads": [5, 10, 20, 20]})").num_heads,
            (std::vector<int64_t>{5, 10, 20, 20}));
}

TEST(UNet2DConfig, refuses_what_it_does_not_implement_by_name) {
  auto message = [](const std::string& json) {
    try {
      m::UNet2DConfig::from_json(json, "unet/config.json");
    } catch (const aniclipart::Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(R"({"class_embed_type": "timestep"})").find("class_embed_type"), std::string::npos);
  EXPECT_NE(message(R"({"addition_embed_type": "text_time"})").find("addition_embed_type"), std::string::npos);
  EXPECT_NE(message(R"({"transformer_layers_per_block": 2})").find("transformer_layers_per_block"), std::string::npos);
  EXPECT_NE(message(R"({"resnet_time_scale_shift": "scale_shift"})").find("resnet_time_scale_shift"), std::string::npos);
  EXPECT_NE(message(R"({"mid_block_type": "UNetMidBlock2DSimpleCrossAttn"})").find("mid_block_type"), std::string::npos);
  EXPECT_NE(message(R"({"_class_name": "UNet3DConditionModel"})").find("UNet2DConditionModel"), std::string::npos);
  EXPECT_NE(message(R"({"down_block_types": ["X", "X", "X", "X"]})").find("unsupported down block"), std::string::npos);
  EXPECT_NE(message("{oops").find("unet/config.json"), std::string::npos);
  // Nulls and defaults spelled out are fine (the tiny config lists every key).
  EXPECT_EQ(message(R"({"class_embed_type": null, "transformer_layers_per_block": 1, "conv_in_kernel": 3})"),
            "no error");
}

TEST(UNet2DConditionModel, real_config_keys_equal_the_sd15_manifest_in_order) {
  const auto config = m::UNet2DConfig::from_file(shared_path(kRealConfigs + "/unet/config.json"));
  m::UNet2DConditionModel unet(config, at::TensorOptions().device(at::kMeta));  // shape-only
  const auto manifest = aniclipart::test::read_manifest_tsv(shared_path("fixtures/manifests/sd15_unet.tsv"));
  const auto keys = m::module_key_shapes(*unet);
  const auto diff = aniclipart::test::compare_keys(keys, manifest);
  EXPECT_TRUE(diff.empty()) << diff;
  ASSERT_EQ(keys.size(), 686u);
  EXPECT_EQ(parameter_count(keys), 859520964);
  for (size_t i = 0; i < keys.size() && i < manifest.size(); ++i) ASSERT_EQ(keys[i].first, manifest[i].first) << i;
}

TEST(UNet2DConditionModel, sd15_text_encoder_keys_equal_the_manifest) {
  m::CLIPTextModel te(m::load_clip_text_config(shared_path(kRealConfigs + "/text_encoder/config.json")),
                      [] { m::ModelOptions o; o.device = at::Device(at::kMeta); return o; }());
  const auto manifest = aniclipart::test::read_manifest_tsv(shared_path("fixtures/manifests/sd15_text_encoder.tsv"));
  const auto keys = m::module_key_shapes(*te);
  EXPECT_TRUE(aniclipart::test::compare_keys(keys, manifest).empty()) << aniclipart::test::compare_keys(keys, manifest);
  EXPECT_EQ(parameter_count(keys), 123060480);
}

TEST(UNet2DConditionModel, parity_case_a_square_single_timestep) {
  EXPECT_LE(run_case(m::load_unet2d(shared_path(kTinySD + "/unet")), "sd_unet_a.safetensors", "expected"), 1e-5);
}

TEST(UNet2DConditionModel, parity_case_b_cfg_batch_nonsquare_per_sample_timesteps) {
  EXPECT_LE(run_case(m::load_unet2d(shared_path(kTinySD + "/unet")), "sd_unet_b.safetensors", "expected"), 1e-5);
}

TEST(UNet2DConditionModel, parity_fp16_weight_file) {
  m::UNet2DConditionModel unet = m::load_unet2d(shared_path(kTinySD + "/unet"), {}, "fp16");
  EXPECT_LE(run_case(unet, "sd_unet_a.safetensors", "expected_fp16_weights"), 1e-5);
}

TEST(UNet2DConditionModel, timestep_forms_agree_and_bad_shapes_are_errors) {
  m::UNet2DConditionModel unet = m::load_unet2d(shared_path(kTinySD + "/unet"));
  at::NoGradGuard no_grad;
  at::manual_seed(5);
  const at::Tensor x = at::randn({2, 4, 8, 8}), ctx = at::randn({2, 6, 32});
  const at::Tensor a = unet->forward(x, at::scalar_tensor(300, at::kLong), ctx);
  const at::Tensor b = unet->forward(x, at::full({2}, 300, at::kLong), ctx);
  EXPECT_TRUE(at::allclose(a, b, 0, 0));
  const at::Tensor c = unet->forward(x, at::tensor({300, 800}, at::kLong), ctx);
  EXPECT_TRUE(at::allclose(a[0], c[0], 0, 0));
  EXPECT_FALSE(at::allclose(a[1], c[1], 1e-3, 1e-3));
  // Latent sizes that are not multiples of 8 upsample to the skip sizes.
  EXPECT_EQ(unet->forward(at::randn({1, 4, 12, 10}), at::scalar_tensor(10, at::kLong), ctx.narrow(0, 0, 1)).sizes(),
            (std::vector<int64_t>{1, 4, 12, 10}));
  EXPECT_THROW(unet->forward(x.unsqueeze(2), at::scalar_tensor(1, at::kLong), ctx), aniclipart::Error);
  EXPECT_THROW(unet->forward(x, at::tensor({1, 2, 3}, at::kLong), ctx), aniclipart::Error);
  EXPECT_THROW(unet->forward(x, at::scalar_tensor(1, at::kLong), at::randn({2, 6, 16})), aniclipart::Error);
}

TEST(TextToImagePipeline, tokenizer_pads_with_endoftext_and_text_encoder_matches_the_fixture) {
  m::TextToImagePipeline p = m::TextToImagePipeline::load(shared_path(kTinySD));
  EXPECT_EQ(p.tokenizer.pad_id(), 49407);  // <|endoftext|>, not the T2V tokenizer's "!" (0)
  // Both fixtures' input_ids are the prompts ["a dog wagging its tail", ""]; case b's hidden states are
  // their rows in CFG order [uncond, cond], case a's the prompt's row.
  const auto b_data = m::safetensors_load_all(shared_path("fixtures/parity/sd_unet_b.safetensors"));
  const auto a_data = m::safetensors_load_all(shared_path("fixtures/parity/sd_unet_a.safetensors"));
  const at::Tensor& ids = b_data.at("input_ids");
  EXPECT_TRUE(at::equal(p.tokenize({"a dog wagging its tail", ""}), ids));
  // The empty prompt: [bos, eos, pad…] with pad = eos = 49407.
  EXPECT_EQ(ids[1][0].item<int64_t>(), 49406);
  EXPECT_EQ(ids[1][1].item<int64_t>(), 49407);
  EXPECT_EQ(ids[1][76].item<int64_t>(), 49407);
  at::NoGradGuard no_grad;
  const at::Tensor hidden = p.encode_prompt(ids);                                  // [2, 77, 32]
  const double rel_b = aniclipart::test::rel_l2(hidden.index_select(0, at::tensor({1, 0}, at::kLong)),
                                                b_data.at("encoder_hidden_states"));
  const double rel_a = aniclipart::test::rel_l2(hidden.narrow(0, 0, 1), a_data.at("encoder_hidden_states"));
  std::cout << "[parity] tiny-sd text_encoder(input_ids): rel-L2 " << rel_b << " (case b), " << rel_a << " (case a)\n";
  EXPECT_LE(rel_b, 1e-5);
  EXPECT_LE(rel_a, 1e-5);
}

TEST(TextToImagePipeline, refuses_a_text_to_video_folder_by_name) {
  try {
    m::TextToImagePipeline::load(shared_path("fixtures/tiny-t2v"));
    FAIL() << "no error";
  } catch (const aniclipart::Error& e) {
    EXPECT_NE(std::string(e.what()).find("UNet3DConditionModel"), std::string::npos) << e.what();
  }
}
