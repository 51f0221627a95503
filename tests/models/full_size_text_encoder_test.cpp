// Full-size networks with random weights (label: slow): the real text-to-video-ms-1.7b text encoder written
// as an fp16 checkpoint with the real key set, loaded strictly and run once.
#include <ATen/ATen.h>
#include <gtest/gtest.h>

#include <filesystem>

#include "aniclipart/models/clip/clip_model.h"
#include "aniclipart/models/text/clip_text_model.h"
#include "test_paths.h"

using namespace aniclipart;
using namespace aniclipart::models;
namespace fs = std::filesystem;

TEST(load_clip_text_model, real_size_fp16_checkpoint_round_trip) {
  const std::string real = test::shared_path("fixtures/manifests/real_configs/text-to-video-ms-1.7b/text_encoder");
  CLIPTextModel src(load_clip_text_config(real + "/config.json"));
  randomize_parameters(*src, 0.02, 7);
  const std::string dir = test::temp_dir() + "/aniclipart_models_full_te";
  fs::remove_all(dir);
  fs::create_directories(dir);
  fs::copy_file(real + "/config.json", dir + "/config.json");
  std::vector<std::pair<std::string, at::Tensor>> half;
  for (const auto& p : src->named_parameters()) half.emplace_back(p.key(), p.value().detach().to(at::kHalf));
  half.emplace_back("text_model.embeddings.position_ids", at::arange(77, at::kLong).unsqueeze(0));
  safetensors_write(dir + "/model.fp16.safetensors", half);
  half.clear();
  EXPECT_EQ(fs::file_size(dir + "/model.fp16.safetensors") / 1000000, (680775680u + 77u * 8u) / 1000000);

  CLIPTextModel m = load_clip_text_model(dir);  // no plain file: falls back to the fp16 variant
  at::NoGradGuard g;
  const at::Tensor ids = at::randint(0, 49408, {2, 77}, at::kLong);
  const CLIPTextOutput a = m->forward(ids);
  EXPECT_EQ(a.last_hidden_state.sizes(), (std::vector<int64_t>{2, 77, 1024}));
  EXPECT_TRUE(at::isfinite(a.last_hidden_state).all().item<bool>());
  // Same as the source model up to the fp16 rounding of the weights.
  const at::Tensor b = src->forward(ids).last_hidden_state;
  EXPECT_LT((a.last_hidden_state - b).norm().item<double>() / b.norm().item<double>(), 2e-2);
  fs::remove_all(dir);
}

TEST(CLIPModel, real_size_vit_b32_image_embedding_runs) {
  CLIPModel clip{CLIPConfig{}};  // transformers defaults = openai/clip-vit-base-patch32
  randomize_parameters(*clip, 0.02, 8);
  at::NoGradGuard g;
  const at::Tensor e = l2_normalize(clip->get_image_features(at::randn({2, 3, 224, 224})));
  EXPECT_EQ(e.sizes(), (std::vector<int64_t>{2, 512}));
  EXPECT_NEAR(e.norm(2, -1).mean().item<double>(), 1.0, 1e-5);
}
