// CLIPTextModel: parity with the float64 reference on the tiny T2V text encoder, keys equal to the real
// checkpoint's manifest (built on the meta device), fp16 weights, bad weights.
#include "aniclipart/models/text/clip_text_model.h"

#include <ATen/ATen.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

#include "aniclipart/core/error.h"
#include "parity_util.h"
#include "test_paths.h"

using namespace aniclipart;
using namespace aniclipart::models;
namespace fs = std::filesystem;

namespace {
const std::string kTiny = "fixtures/tiny-t2v/text_encoder";
}

TEST(CLIPTextModel, forward_matches_reference_on_tiny_t2v_encoder) {
  CLIPTextModel m = load_clip_text_model(test::shared_path(kTiny));
  SafetensorsFile f = SafetensorsFile::open(test::shared_path("fixtures/parity/text_encoder.safetensors"));
  at::NoGradGuard g;
  CLIPTextOutput out = m->forward(f.tensor("input_ids"));
  ASSERT_EQ(out.last_hidden_state.sizes(), f.tensor("last_hidden_state").sizes());
  const double e_h = test::rel_l2(out.last_hidden_state, f.tensor("last_hidden_state"));
  const double e_p = test::rel_l2(out.pooler_output, f.tensor("pooler_output"));
  std::printf("text_encoder parity: last_hidden_state rel-L2 %.3g max-abs %.3g; pooler rel-L2 %.3g max-abs %.3g\n", e_h,
              test::max_abs(out.last_hidden_state, f.tensor("last_hidden_state")), e_p,
              test::max_abs(out.pooler_output, f.tensor("pooler_output")));
  EXPECT_LT(e_h, 1e-5);
  EXPECT_LT(e_p, 1e-5);
}

TEST(CLIPTextModel, forward_with_fp16_weights_stays_close) {
  const std::string dir = test::temp_dir() + "/aniclipart_models_te_fp16";
  fs::remove_all(dir);
  fs::create_directories(dir);
  fs::copy_file(test::shared_path(kTiny + "/config.json"), dir + "/config.json");
  std::vector<std::pair<std::string, at::Tensor>> half;
  for (const auto& [k, t] : safetensors_load_all(test::shared_path(kTiny + "/model.safetensors")))
    half.emplace_back(k, t.to(at::kHalf));
  half.emplace_back("text_model.embeddings.position_ids", at::arange(77, at::kLong).unsqueeze(0));  // legacy extra key
  safetensors_write(dir + "/model.fp16.safetensors", half);
  CLIPTextModel m = load_clip_text_model(dir, {}, "fp16");
  EXPECT_EQ(m->text_model->final_layer_norm->weight.scalar_type(), at::kFloat);
  SafetensorsFile f = SafetensorsFile::open(test::shared_path("fixtures/parity/text_encoder.safetensors"));
  at::NoGradGuard g;
  const double e = test::rel_l2(m->forward(f.tensor("input_ids")).last_hidden_state, f.tensor("last_hidden_state"));
  std::printf("text_encoder with fp16-rounded weights: rel-L2 %.3g\n", e);
  EXPECT_LT(e, 5e-3);  // fp16 rounding of the weights, computed in float32
  EXPECT_GT(e, 1e-6);  // ... and it really used the rounded weights
}

TEST(CLIPTextModel, forward_on_cuda_in_half_precision) {
  if (!at::hasCUDA()) GTEST_SKIP() << "no CUDA device";
  SafetensorsFile f = SafetensorsFile::open(test::shared_path("fixtures/parity/text_encoder.safetensors"));
  for (auto dt : {at::kHalf, at::kBFloat16}) {
    ModelOptions o;
    o.device = at::Device(at::kCUDA);
    o.dtype = dt;
    CLIPTextModel m = load_clip_text_model(test::shared_path(kTiny), o);
    at::NoGradGuard g;
    const CLIPTextOutput out = m->forward(f.tensor("input_ids"));
    EXPECT_EQ(out.last_hidden_state.scalar_type(), dt);
    EXPECT_LT(test::rel_l2(out.last_hidden_state, f.tensor("last_hidden_state")), dt == at::kHalf ? 5e-3 : 3e-2);
  }
}

TEST(CLIPTextModel, attention_mask_leaves_unpadded_positions_unchanged) {
  CLIPTextModel m = load_clip_text_model(test::shared_path(kTiny));
  SafetensorsFile f = SafetensorsFile::open(test::shared_path("fixtures/parity/text_encoder.safetensors"));
  at::NoGradGuard g;
  const at::Tensor ids = f.tensor("input_ids");
  at::Tensor mask = ids.ne(0).to(at::kLong);
  mask.select(1, 0).fill_(1);
  const CLIPTextOutput a = m->forward(ids), b = m->forward(ids, mask);
  // Causal attention: positions up to the eos never see the padding, so they agree with and without the mask.
  EXPECT_LT(test::max_abs(a.pooler_output, b.pooler_output), 1e-6);
}

TEST(CLIPTextModel, keys_equal_real_checkpoint_manifest_on_meta_device) {
  const CLIPTextConfig c =
      load_clip_text_config(test::shared_path("fixtures/manifests/real_configs/text-to-video-ms-1.7b/text_encoder/config.json"));
  EXPECT_EQ(c.num_hidden_layers, 23);
  EXPECT_EQ(c.hidden_act, "gelu");
  ModelOptions meta;
  meta.device = at::Device(at::kMeta);
  CLIPTextModel m(c, meta);
  const auto want = test::read_manifest_tsv(test::shared_path("fixtures/manifests/t2v_text_encoder.tsv"));
  const auto got = module_key_shapes(*m);
  EXPECT_EQ(test::compare_keys(got, want), "");
  EXPECT_EQ(got.size(), 372u);
  int64_t params = 0;
  for (const auto& p : m->parameters()) params += p.numel();
  EXPECT_EQ(params, 340387840);
}

TEST(load_clip_text_model, reports_every_weight_problem) {
  const std::string dir = test::temp_dir() + "/aniclipart_models_te_bad";
  fs::remove_all(dir);
  fs::create_directories(dir);
  fs::copy_file(test::shared_path(kTiny + "/config.json"), dir + "/config.json");
  auto w = safetensors_load_all(test::shared_path(kTiny + "/model.safetensors"));
  w.erase("text_model.final_layer_norm.bias");
  w["text_model.encoder.layers.0.mlp.fc1.weight"] = at::zeros({3, 3});
  w["text_model.extra.weight"] = at::zeros({2});
  std::vector<std::pair<std::string, at::Tensor>> v(w.begin(), w.end());
  safetensors_write(dir + "/model.safetensors", v);
  try {
    load_clip_text_model(dir);
    FAIL();
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_EQ(e.kind(), ErrorKind::BadInput);
    EXPECT_NE(msg.find("missing key 'text_model.final_layer_norm.bias'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("unexpected key 'text_model.extra.weight'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("'text_model.encoder.layers.0.mlp.fc1.weight': expected shape [64, 32]"), std::string::npos) << msg;
  }
  fs::remove(dir + "/model.safetensors");
  EXPECT_THROW(load_clip_text_model(dir), Error);
}
