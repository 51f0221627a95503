#include "aniclipart/models/vae/autoencoder_kl.h"

#include <ATen/ATen.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "aniclipart/core/error.h"
#include "aniclipart/models/io/safetensors.h"
#include "aniclipart/models/io/weights.h"
#include "models/parity_util.h"
#include "test_paths.h"

namespace m = aniclipart::models;
using aniclipart::test::shared_path;

namespace {

const std::string kTinyVae = "fixtures/tiny-t2v/vae";

void check_vae_case(const std::string& fixture) {
  m::AutoencoderKL vae = m::load_autoencoder_kl(shared_path(kTinyVae));
  const auto data = m::safetensors_load_all(shared_path("fixtures/parity/" + fixture));
  at::NoGradGuard no_grad;
  const m::LatentDistribution post = vae->encode(data.at("image"));
  const at::Tensor decoded = vae->decode(data.at("decode_input"));
  const std::vector<std::pair<std::string, at::Tensor>> outputs{
      {"latent_mean", post.mean}, {"latent_logvar", post.logvar}, {"latent_std", post.std()}, {"decoded", decoded}};
  for (const auto& [name, got] : outputs) {
    const at::Tensor& want = data.at(name);
    ASSERT_EQ(got.sizes(), want.sizes()) << name;
    const double rel = aniclipart::test::rel_l2(got, want), mx = aniclipart::test::max_abs(got, want);
    std::cout << "[parity] " << fixture << " " << name << ": rel-L2 " << rel << ", max-abs " << mx << "\n";
    EXPECT_LE(rel, 1e-5) << name;
  }
}

}  // namespace

TEST(VAEConfig, parses_tiny_and_real_configs) {
  const auto tiny = m::VAEConfig::from_file(shared_path(kTinyVae + "/config.json"));
  EXPECT_EQ(tiny.block_out_channels, (std::vector<int64_t>{16, 32, 32, 32}));
  EXPECT_EQ(tiny.norm_num_groups, 8);
  EXPECT_EQ(tiny.layers_per_block, 2);
  EXPECT_EQ(tiny.downsample_factor(), 8);
  const auto real =
      m::VAEConfig::from_file(shared_path("fixtures/manifests/real_configs/text-to-video-ms-1.7b/vae/config.json"));
  EXPECT_DOUBLE_EQ(real.scaling_factor, 0.18215);
  EXPECT_TRUE(real.mid_block_add_attention);  // absent from the 0.15 config: default
  EXPECT_THROW(m::VAEConfig::from_json(R"({"down_block_types": ["DownBlock2D"]})"), aniclipart::Error);
  EXPECT_THROW(m::VAEConfig::from_json(R"({"shift_factor": 0.1})"), aniclipart::Error);
}

TEST(AutoencoderKL, real_config_keys_equal_the_manifest_exactly) {
  const auto config =
      m::VAEConfig::from_file(shared_path("fixtures/manifests/real_configs/text-to-video-ms-1.7b/vae/config.json"));
  m::AutoencoderKL vae(config, at::TensorOptions().device(at::kMeta));
  const auto manifest = aniclipart::test::read_manifest_tsv(shared_path("fixtures/manifests/t2v_vae.tsv"));
  const auto keys = m::module_key_shapes(*vae);
  const auto diff = aniclipart::test::compare_keys(keys, manifest);
  EXPECT_TRUE(diff.empty()) << diff;
  ASSERT_EQ(keys.size(), 248u);
  int64_t params = 0;
  for (const auto& [k, shape] : keys) {
    int64_t n = 1;
    for (int64_t s : shape) n *= s;
    params += n;
  }
  EXPECT_EQ(params, 83653863);
  for (size_t i = 0; i < keys.size() && i < manifest.size(); ++i) ASSERT_EQ(keys[i].first, manifest[i].first) << i;
}

TEST(AutoencoderKL, parity_case_a) { check_vae_case("vae_a.safetensors"); }
TEST(AutoencoderKL, parity_case_b_nonsquare_batch2) { check_vae_case("vae_b.safetensors"); }

TEST(vae_legacy_key_alias, maps_only_mid_block_attention_names) {
  EXPECT_EQ(m::vae_legacy_key_alias("encoder.mid_block.attentions.0.query.weight"),
            "encoder.mid_block.attentions.0.to_q.weight");
  EXPECT_EQ(m::vae_legacy_key_alias("decoder.mid_block.attentions.0.proj_attn.bias"),
            "decoder.mid_block.attentions.0.to_out.0.bias");
  EXPECT_EQ(m::vae_legacy_key_alias("decoder.mid_block.attentions.0.group_norm.bias"),
            "decoder.mid_block.attentions.0.group_norm.bias");
  EXPECT_EQ(m::vae_legacy_key_alias("encoder.down_blocks.0.resnets.0.conv1.weight"),
            "encoder.down_blocks.0.resnets.0.conv1.weight");
}

TEST(AutoencoderKL, loads_a_checkpoint_with_legacy_attention_names) {
  // Rewrite the tiny VAE with diffusers-0.15 names, as the real text-to-video-ms-1.7b file has them.
  const auto dir = std::filesystem::path(aniclipart::test::temp_dir()) / "aniclipart_vae_legacy";
  std::filesystem::create_directories(dir);
  std::filesystem::copy_file(shared_path(kTinyVae + "/config.json"), dir / "config.json",
                             std::filesystem::copy_options::overwrite_existing);
  const auto tensors = m::safetensors_load_all(shared_path(kTinyVae + "/diffusion_pytorch_model.safetensors"));
  std::vector<std::pair<std::string, at::Tensor>> renamed;
  size_t legacy = 0;
  for (const auto& [k, v] : tensors) {
    std::string key = k;
    for (const auto& [cur, old] : std::vector<std::pair<std::string, std::string>>{
             {".to_q.", ".query."}, {".to_k.", ".key."}, {".to_v.", ".value."}, {".to_out.0.", ".proj_attn."}}) {
      const size_t p = key.find("mid_block.attentions.0" + cur);
      if (p != std::string::npos) {
        key.replace(p + std::string("mid_block.attentions.0").size(), cur.size(), old);
        ++legacy;
      }
    }
    renamed.emplace_back(key, v);
  }
  ASSERT_EQ(legacy, 16u);
  m::safetensors_write((dir / "diffusion_pytorch_model.safetensors").string(), renamed);
  m::AutoencoderKL a = m::load_autoencoder_kl(dir.string());
  m::AutoencoderKL b = m::load_autoencoder_kl(shared_path(kTinyVae));
  at::NoGradGuard no_grad;
  const at::Tensor z = at::randn({1, 4, 2, 3});
  EXPECT_TRUE(at::equal(a->decode(z), b->decode(z)));
}

TEST(AutoencoderKL, encoder_checkpointing_gives_the_same_gradients) {
  m::AutoencoderKL vae = m::load_autoencoder_kl(shared_path(kTinyVae));
  at::manual_seed(7);
  const at::Tensor image = at::rand({2, 3, 16, 16}) * 2 - 1;
  const at::Tensor weight = at::randn({2, 4, 2, 2});
  auto run = [&](bool checkpoint) {
    vae->set_encoder_checkpointing(checkpoint);
    vae->zero_grad();
    at::Tensor x = image.clone().requires_grad_(true);
    const m::LatentDistribution post = vae->encode(x);
    const at::Tensor loss = (post.mean * weight).sum() + post.logvar.square().sum();
    loss.backward();
    const at::Tensor conv_grad = vae->encoder->down_blocks[1]->resnets[0]->conv1->weight.grad().clone();
    return std::make_pair(x.grad().clone(), conv_grad);
  };
  const auto plain = run(false), ckpt = run(true);
  ASSERT_TRUE(plain.first.defined() && ckpt.first.defined());
  EXPECT_GT(plain.first.abs().sum().item<double>(), 0.0);
  EXPECT_TRUE(at::allclose(plain.first, ckpt.first, 1e-5, 1e-6));
  EXPECT_TRUE(at::allclose(plain.second, ckpt.second, 1e-5, 1e-6));
}

TEST(LatentDistribution, sample_is_reparameterised_and_seeded) {
  m::LatentDistribution d{at::zeros({1, 4, 2, 2}).requires_grad_(true), at::zeros({1, 4, 2, 2}).requires_grad_(true)};
  at::Generator g1 = at::detail::createCPUGenerator(5), g2 = at::detail::createCPUGenerator(5);
  const at::Tensor s1 = d.sample(g1), s2 = d.sample(g2);
  EXPECT_TRUE(at::equal(s1, s2));
  s1.sum().backward();
  EXPECT_TRUE(at::allclose(d.mean.grad(), at::ones({1, 4, 2, 2})));
  EXPECT_TRUE(d.logvar.grad().defined());
}

TEST(AutoencoderKL, bfloat16_parameters_run_and_stay_close_to_float32) {
  m::ModelOptions bf16;
  bf16.dtype = at::kBFloat16;
  m::AutoencoderKL vae = m::load_autoencoder_kl(shared_path(kTinyVae), bf16);
  const auto data = m::safetensors_load_all(shared_path("fixtures/parity/vae_a.safetensors"));
  at::NoGradGuard no_grad;
  const at::Tensor mean = vae->encode(data.at("image").to(at::kBFloat16)).mean;
  const at::Tensor decoded = vae->decode(data.at("decode_input").to(at::kBFloat16));
  EXPECT_EQ(decoded.scalar_type(), at::kBFloat16);
  const double rel_mean = aniclipart::test::rel_l2(mean, data.at("latent_mean"));
  const double rel_dec = aniclipart::test::rel_l2(decoded, data.at("decoded"));
  std::cout << "[precision] vae_a in bfloat16 on CPU: mean rel-L2 " << rel_mean << ", decoded rel-L2 " << rel_dec << "\n";
  EXPECT_LT(rel_mean, 5e-2);
  EXPECT_LT(rel_dec, 5e-2);
}
