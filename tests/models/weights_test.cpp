// Weight loading into modules (strict, all problems at once), sharded checkpoints, model resolution.
#include "aniclipart/models/io/weights.h"

#include <ATen/ATen.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "aniclipart/core/error.h"
#include "aniclipart/models/io/model_resolve.h"
#include "aniclipart/models/nn/layers.h"
#include "test_paths.h"

using namespace aniclipart;
using namespace aniclipart::models;
namespace fs = std::filesystem;

namespace {

// A two-level module: "proj.weight" [3, 2], "proj.bias" [3], "norm.weight"/"norm.bias" [3], "scale" 0-d.
struct TinyImpl : torch::nn::Module {
  TinyImpl() {
    scale = register_parameter("scale", at::empty({}, at::kFloat));
    proj = register_module("proj", Linear(2, 3, true, at::kFloat));
    norm = register_module("norm", LayerNorm(3, 1e-5, at::kFloat));
  }
  at::Tensor scale;
  Linear proj{nullptr};
  LayerNorm norm{nullptr};
};
TORCH_MODULE(Tiny);

std::string fresh_dir(const std::string& name) {
  fs::path d = fs::path(test::temp_dir()) / ("aniclipart_models_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d.string();
}

std::vector<std::pair<std::string, at::Tensor>> good_tensors(at::ScalarType dt = at::kFloat) {
  return {{"scale", at::full({}, 2.5, dt)},
          {"proj.weight", at::arange(6, at::kFloat).reshape({3, 2}).to(dt)},
          {"proj.bias", at::ones({3}, dt)},
          {"norm.weight", at::full({3}, 0.5, dt)},
          {"norm.bias", at::zeros({3}, dt)}};
}

std::string load_error(torch::nn::Module& m, const std::string& path, const WeightLoadOptions& o = {}) {
  try {
    load_weights(m, WeightIndex::open(path), o);
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::BadInput);
    return e.what();
  }
  ADD_FAILURE() << "no error";
  return "";
}

}  // namespace

TEST(load_weights, fills_parameters_by_name) {
  const std::string dir = fresh_dir("load_ok");
  safetensors_write(dir + "/m.safetensors", good_tensors());
  Tiny m;
  WeightLoadReport r = load_weights(*m, WeightIndex::open(dir + "/m.safetensors"));
  EXPECT_EQ(r.loaded, 5u);
  EXPECT_FLOAT_EQ(m->scale.item<float>(), 2.5f);
  EXPECT_FLOAT_EQ(m->proj->weight[2][1].item<float>(), 5.f);
  EXPECT_FLOAT_EQ(m->norm->weight[0].item<float>(), 0.5f);
}

TEST(load_weights, converts_fp16_and_bf16_to_module_dtype) {
  for (auto dt : {at::kHalf, at::kBFloat16}) {
    const std::string dir = fresh_dir("load_half");
    safetensors_write(dir + "/m.safetensors", good_tensors(dt));
    Tiny m;
    load_weights(*m, WeightIndex::open(dir + "/m.safetensors"));
    EXPECT_EQ(m->proj->weight.scalar_type(), at::kFloat);
    EXPECT_FLOAT_EQ(m->proj->weight[1][1].item<float>(), 3.f);
  }
}

TEST(load_weights, reports_missing_unexpected_misshaped_and_mistyped_keys_together) {
  const std::string dir = fresh_dir("load_bad");
  auto ts = good_tensors();
  ts.erase(ts.begin() + 2);                                  // proj.bias missing
  ts[1].second = at::zeros({2, 3});                          // proj.weight mis-shaped
  ts[2].second = at::zeros({3}, at::kLong);                  // norm.weight wrong dtype
  ts.emplace_back("extra.weight", at::zeros({4}));           // unexpected
  safetensors_write(dir + "/m.safetensors", ts);
  Tiny m;
  const std::string msg = load_error(*m, dir + "/m.safetensors");
  EXPECT_NE(msg.find(dir + "/m.safetensors"), std::string::npos) << msg;
  EXPECT_NE(msg.find("missing key 'proj.bias' (expected shape [3]"), std::string::npos) << msg;
  EXPECT_NE(msg.find("unexpected key 'extra.weight' [4] F32"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'proj.weight': expected shape [3, 2] (F32), file has [2, 3] (F32)"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'norm.weight': expected dtype F32 [3], file has I64"), std::string::npos) << msg;
  EXPECT_NE(msg.find("1 missing, 1 unexpected, 2 mis-shaped"), std::string::npos) << msg;
}

TEST(load_weights, applies_rename_ignore_and_optional) {
  const std::string dir = fresh_dir("load_alias");
  auto ts = good_tensors();
  ts[1].first = "proj.legacy_w";                             // the model's alias table maps it back
  ts.emplace_back("embeddings.position_ids", at::arange(4, at::kLong).unsqueeze(0));
  ts.erase(ts.begin());                                      // "scale" absent but optional
  safetensors_write(dir + "/m.safetensors", ts);
  Tiny m;
  WeightLoadOptions o;
  o.rename = [](const std::string& k) { return k == "proj.legacy_w" ? std::string("proj.weight") : k; };
  o.ignore = {"*.position_ids"};
  o.optional = {"scale"};
  WeightLoadReport r = load_weights(*m, WeightIndex::open(dir + "/m.safetensors"), o);
  EXPECT_EQ(r.loaded, 4u);
  ASSERT_EQ(r.ignored.size(), 1u);
  EXPECT_EQ(r.renamed, (std::vector<std::string>{"proj.legacy_w -> proj.weight"}));
  EXPECT_FLOAT_EQ(m->proj->weight[2][0].item<float>(), 4.f);
  WeightLoadOptions no_ignore;
  no_ignore.rename = o.rename;
  const std::string msg = load_error(*m, dir + "/m.safetensors", no_ignore);
  EXPECT_NE(msg.find("unexpected key 'embeddings.position_ids'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("missing key 'scale'"), std::string::npos) << msg;
}

TEST(load_weights, rejects_header_that_lies_about_offsets) {
  const std::string dir = fresh_dir("load_lie");
  std::string header = R"({"proj.bias":{"dtype":"F32","shape":[3],"data_offsets":[0,16]}})";
  std::string bytes;
  for (int i = 0; i < 8; ++i) bytes.push_back(static_cast<char>((header.size() >> (8 * i)) & 0xff));
  bytes += header + std::string(16, '\0');
  std::ofstream(dir + "/m.safetensors", std::ios::binary) << bytes;
  Tiny m;
  EXPECT_NE(load_error(*m, dir + "/m.safetensors").find("needs 12 bytes but data_offsets give 16"), std::string::npos);
}

TEST(WeightIndex, opens_sharded_checkpoint) {
  const std::string dir = fresh_dir("sharded");
  auto ts = good_tensors();
  safetensors_write(dir + "/model-00001-of-00002.safetensors", {ts[0], ts[1]});
  safetensors_write(dir + "/model-00002-of-00002.safetensors", {ts[2], ts[3], ts[4]});
  std::ofstream(dir + "/model.safetensors.index.json")
      << R"({"metadata":{},"weight_map":{"scale":"model-00001-of-00002.safetensors",)"
      << R"("proj.weight":"model-00001-of-00002.safetensors","proj.bias":"model-00002-of-00002.safetensors",)"
      << R"("norm.weight":"model-00002-of-00002.safetensors","norm.bias":"model-00002-of-00002.safetensors"}})";
  EXPECT_EQ(find_weights_file(dir, "model"), dir + "/model.safetensors.index.json");
  WeightIndex idx = WeightIndex::open(find_weights_file(dir, "model"));
  EXPECT_EQ(idx.keys().size(), 5u);
  Tiny m;
  EXPECT_EQ(load_weights(*m, idx).loaded, 5u);
  EXPECT_FLOAT_EQ(m->norm->weight[2].item<float>(), 0.5f);
  // An index that names a shard that does not exist.
  std::ofstream(dir + "/bad.safetensors.index.json") << R"({"weight_map":{"scale":"gone.safetensors"}})";
  EXPECT_THROW(WeightIndex::open(dir + "/bad.safetensors.index.json"), Error);
}

TEST(find_weights_file, prefers_variant_and_falls_back_to_fp16) {
  const std::string dir = fresh_dir("variants");
  safetensors_write(dir + "/diffusion_pytorch_model.fp16.safetensors", good_tensors(at::kHalf));
  EXPECT_EQ(find_weights_file(dir, "diffusion_pytorch_model", "fp16"), dir + "/diffusion_pytorch_model.fp16.safetensors");
  EXPECT_EQ(find_weights_file(dir, "diffusion_pytorch_model"), dir + "/diffusion_pytorch_model.fp16.safetensors");
  try {
    find_weights_file(dir, "model");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("model.safetensors"), std::string::npos);
  }
}

TEST(resolve_model, finds_directory_hub_cache_and_env) {
  const std::string dir = test::shared_path("fixtures/tiny-t2v");
  ResolvedModel m = resolve_model(dir);
  EXPECT_TRUE(m.is_pipeline);
  EXPECT_EQ(component_dir(m, "text_encoder"), dir + "/text_encoder");
  EXPECT_FALSE(resolve_model(test::shared_path("fixtures/tiny-clip")).is_pipeline);

  const std::string hub = fresh_dir("hub");
  const fs::path snap = fs::path(hub) / "models--org--tiny" / "snapshots" / "abc123";
  fs::create_directories(snap);
  fs::create_directories(fs::path(hub) / "models--org--tiny" / "refs");
  std::ofstream(fs::path(hub) / "models--org--tiny" / "refs" / "main") << "abc123";
  std::ofstream(snap / "config.json") << "{}";
  setenv("HF_HUB_CACHE", hub.c_str(), 1);
  EXPECT_EQ(resolve_model("org/tiny").root, snap.string());
  setenv("ANICLIPART_MODEL", "org/tiny", 1);
  EXPECT_EQ(resolve_model("").how.rfind("$ANICLIPART_MODEL", 0), 0u);
  try {
    resolve_model("org/absent");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::BadInput);
    EXPECT_NE(std::string(e.what()).find("models--org--absent"), std::string::npos) << e.what();
  }
  unsetenv("HF_HUB_CACHE");
  unsetenv("ANICLIPART_MODEL");
}

TEST(require_files, names_every_missing_file) {
  const std::string dir = test::shared_path("fixtures/tiny-t2v/text_encoder");
  EXPECT_NO_THROW(require_files(dir, {"config.json", "model.safetensors|model.fp16.safetensors"}, "text encoder"));
  try {
    require_files(dir, {"config.json", "a.json", "b.safetensors|c.safetensors"}, "text encoder");
    FAIL();
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("a.json"), std::string::npos);
    EXPECT_NE(msg.find("b.safetensors|c.safetensors"), std::string::npos);
  }
}
