// CLIPModel and XCLIPModel: parity with the float64 reference on the tiny fixtures, preprocessing close to
// PIL, keys equal to the real checkpoints' manifests (built on the meta device).
#include <ATen/ATen.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "aniclipart/core/error.h"
#include "aniclipart/models/clip/clip_model.h"
#include "aniclipart/models/clip/image_preprocess.h"
#include "aniclipart/models/clip/xclip_model.h"
#include "parity_util.h"
#include "test_paths.h"

using namespace aniclipart;
using namespace aniclipart::models;
namespace fs = std::filesystem;

namespace {

void expect_close(const char* what, const at::Tensor& got, const at::Tensor& want, double tol = 1e-5) {
  ASSERT_EQ(got.sizes(), want.sizes()) << what;
  const double e = test::rel_l2(got, want);
  std::printf("%s: rel-L2 %.3g max-abs %.3g\n", what, e, test::max_abs(got, want));
  EXPECT_LT(e, tol) << what;
}

// Writes the "config" object of a manifest JSON as a config.json file and returns its path.
std::string manifest_config(const std::string& manifest, const std::string& name) {
  std::ifstream in(test::shared_path("fixtures/manifests/" + manifest));
  const nlohmann::json j = nlohmann::json::parse(in);
  const std::string path = test::temp_dir() + "/aniclipart_models_" + name + "_config.json";
  std::ofstream(path) << j["config"].dump();
  return path;
}

int64_t count_params(torch::nn::Module& m) {
  int64_t n = 0;
  for (const auto& p : m.parameters()) n += p.numel();
  return n;
}

}  // namespace

TEST(CLIPModel, forward_matches_reference_on_tiny_clip) {
  CLIPModel m = load_clip_model(test::shared_path("fixtures/tiny-clip"));
  SafetensorsFile f = SafetensorsFile::open(test::shared_path("fixtures/parity/clip.safetensors"));
  at::NoGradGuard g;
  const CLIPOutput o = m->forward(f.tensor("pixel_values"), f.tensor("input_ids"), f.tensor("attention_mask"));
  expect_close("clip vision_last_hidden_state", o.vision_last_hidden_state, f.tensor("vision_last_hidden_state"));
  expect_close("clip text_last_hidden_state", o.text_last_hidden_state, f.tensor("text_last_hidden_state"));
  expect_close("clip image_features", o.image_features, f.tensor("image_features"));
  expect_close("clip text_features", o.text_features, f.tensor("text_features"));
  expect_close("clip image_embeds", o.image_embeds, f.tensor("image_embeds"));
  expect_close("clip text_embeds", o.text_embeds, f.tensor("text_embeds"));
  expect_close("clip logits_per_image", o.logits_per_image, f.tensor("logits_per_image"));
  expect_close("clip logits_per_text", o.logits_per_text, f.tensor("logits_per_text"));
  EXPECT_NEAR(m->logit_scale.item<double>(), f.tensor("logit_scale").item<double>(), 1e-6);
}

TEST(preprocess_images, clip_bicubic_is_close_to_pil) {
  SafetensorsFile f = SafetensorsFile::open(test::shared_path("fixtures/parity/clip.safetensors"));
  const ImageProcessorConfig c = load_image_processor_config(test::shared_path("fixtures/tiny-clip/preprocessor_config.json"));
  EXPECT_EQ(c.resample, 3);
  const at::Tensor px = preprocess_images(f.tensor("raw_images_uint8"), c);
  ASSERT_EQ(px.sizes(), f.tensor("pixel_values").sizes());
  const double e = test::max_abs(px, f.tensor("pixel_values"));
  std::printf("clip preprocessing max-abs %.3g (mean-abs %.3g)\n", e,
              (px - f.tensor("pixel_values")).abs().mean().item<double>());
  EXPECT_LT(e, 0.05);
}

TEST(preprocess_images, videomae_bilinear_is_close_to_pil) {
  SafetensorsFile f = SafetensorsFile::open(test::shared_path("fixtures/parity/xclip.safetensors"));
  const ImageProcessorConfig c =
      load_image_processor_config(test::shared_path("fixtures/tiny-xclip/preprocessor_config.json"));
  const at::Tensor px = preprocess_images(f.tensor("raw_videos_uint8"), c);
  ASSERT_EQ(px.sizes(), f.tensor("pixel_values").sizes());
  const double e = test::max_abs(px, f.tensor("pixel_values"));
  std::printf("xclip preprocessing max-abs %.3g (mean-abs %.3g)\n", e,
              (px - f.tensor("pixel_values")).abs().mean().item<double>());
  EXPECT_LT(e, 0.05);
}

TEST(XCLIPModel, forward_matches_reference_on_tiny_xclip) {
  XCLIPModel m = load_xclip_model(test::shared_path("fixtures/tiny-xclip"));
  SafetensorsFile f = SafetensorsFile::open(test::shared_path("fixtures/parity/xclip.safetensors"));
  at::NoGradGuard g;
  const XCLIPOutput o = m->forward(f.tensor("pixel_values"), f.tensor("input_ids"), f.tensor("attention_mask"));
  expect_close("xclip vision_last_hidden_state", o.vision_last_hidden_state, f.tensor("vision_last_hidden_state"));
  expect_close("xclip text_last_hidden_state", o.text_last_hidden_state, f.tensor("text_last_hidden_state"));
  expect_close("xclip mit_pooled", o.mit_pooled, f.tensor("mit_pooled"));
  expect_close("xclip video_embeds", o.video_embeds, f.tensor("video_embeds"));
  expect_close("xclip text_embeds", o.text_embeds, f.tensor("text_embeds"));
  expect_close("xclip logits_per_video", o.logits_per_video, f.tensor("logits_per_video"));
  expect_close("xclip logits_per_text", o.logits_per_text, f.tensor("logits_per_text"));
  expect_close("xclip video_features", m->get_video_features(f.tensor("pixel_values")), f.tensor("video_features"));
  expect_close("xclip text_features", m->get_text_features(f.tensor("input_ids"), f.tensor("attention_mask")),
               f.tensor("text_features"));
}

TEST(CLIPModel, keys_equal_real_clip_vit_b32_manifest) {
  ModelOptions meta;
  meta.device = at::Device(at::kMeta);
  CLIPModel m(load_clip_config(manifest_config("clip_vit_base_patch32.json", "clip")), meta);
  const auto want = test::read_manifest_tsv(test::shared_path("fixtures/manifests/clip_vit_base_patch32.tsv"));
  EXPECT_EQ(test::compare_keys(module_key_shapes(*m), want), "");
  EXPECT_EQ(module_key_shapes(*m).size(), 398u);
  EXPECT_EQ(count_params(*m), 151277313);
}

TEST(XCLIPModel, keys_equal_real_xclip_b32_manifest) {
  ModelOptions meta;
  meta.device = at::Device(at::kMeta);
  XCLIPModel m(load_xclip_config(manifest_config("xclip_base_patch32.json", "xclip")), meta);
  const auto want = test::read_manifest_tsv(test::shared_path("fixtures/manifests/xclip_base_patch32.tsv"));
  EXPECT_EQ(test::compare_keys(module_key_shapes(*m), want), "");
  EXPECT_EQ(module_key_shapes(*m).size(), 591u);
  EXPECT_EQ(count_params(*m), 196585729);
}

TEST(XCLIPModel, forward_rejects_wrong_frame_count) {
  XCLIPModel m = load_xclip_model(test::shared_path("fixtures/tiny-xclip"));
  at::NoGradGuard g;
  EXPECT_THROW(m->get_video_features(at::zeros({1, 3, 3, 32, 32})), Error);
}
