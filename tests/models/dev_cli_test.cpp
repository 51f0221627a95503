// `aniclipart dev tokenize|forward|keys` end to end: manifests reproduced exactly, fixture parity through
// files, and bad weights → exit code 2 with every problem in the message.
#include <ATen/ATen.h>
#include <gtest/gtest.h>
#include <torch/version.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "aniclipart/models/io/safetensors.h"
#include "parity_util.h"
#include "support/cli_runner.h"
#include "test_paths.h"

using namespace aniclipart;
using namespace aniclipart::models;
namespace fs = std::filesystem;

namespace {

struct CliResult {
  int code = -1;
  std::string out;  // stdout, then stderr
};

// The CLI under test (ANICLIPART_CLI in the environment overrides the built one).
CliResult run_cli(const std::string& args) {
  const char* override_cli = std::getenv("ANICLIPART_CLI");
  const test::CliRun r = test::run_cli(override_cli ? override_cli : ANICLIPART_CLI, args);
  return {r.code, r.out + r.err};
}

std::string fx(const std::string& rel) { return test::shared_path("fixtures/" + rel); }

// An empty scratch folder for the running test; `name` says what it holds.
std::string tmp_dir(const std::string& name) { return test::scratch_dir("dev_cli_" + name).string(); }

// Manifest TSV rows as "key\tshape\n" lines, in the file's order.
std::string manifest_lines(const std::string& tsv) { return test::manifest_key_shape_lines(fx("manifests/" + tsv)); }

std::string config_of_manifest(const std::string& json, const std::string& dir) {
  std::ifstream in(fx("manifests/" + json));
  const std::string path = dir + "/config.json";
  std::ofstream(path) << nlohmann::json::parse(in)["config"].dump();
  return path;
}

}  // namespace

TEST(dev_keys, text_encoder_equals_real_manifest) {
  const CliResult r = run_cli("dev keys --component text_encoder --config " +
                        fx("manifests/real_configs/text-to-video-ms-1.7b/text_encoder/config.json"));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(r.out, manifest_lines("t2v_text_encoder.tsv"));
}

TEST(dev_keys, clip_and_xclip_equal_real_manifests) {
  const std::string dir = tmp_dir("keys");
  CliResult r = run_cli("dev keys --component clip --config " + config_of_manifest("clip_vit_base_patch32.json", dir));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(r.out, manifest_lines("clip_vit_base_patch32.tsv"));
  r = run_cli("dev keys --component xclip --config " + config_of_manifest("xclip_base_patch32.json", dir));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(r.out, manifest_lines("xclip_base_patch32.tsv"));
}

TEST(dev_tokenize, reproduces_fixture_ids) {
  const std::string dir = tmp_dir("tokenize");
  std::ifstream in(fx("parity/tokens.json"));
  nlohmann::json prompts = nlohmann::json::array();
  const nlohmann::json fixture = nlohmann::json::parse(in);
  for (const auto& row : fixture["prompts"]) prompts.push_back(row["prompt"]);
  ASSERT_EQ(prompts.size(), 30u);
  std::ofstream(dir + "/prompts.json") << prompts.dump();
  const CliResult r = run_cli("dev tokenize --model " + fx("tiny-t2v") + " --prompts " + dir + "/prompts.json -o " + dir +
                        "/ids.safetensors");
  ASSERT_EQ(r.code, 0) << r.out;
  const at::Tensor got = SafetensorsFile::open(dir + "/ids.safetensors").tensor("input_ids");
  EXPECT_TRUE(at::equal(got, SafetensorsFile::open(fx("parity/tokens.safetensors")).tensor("input_ids")));
  std::ofstream(dir + "/bad.json") << R"({"not": "an array"})";
  EXPECT_EQ(run_cli("dev tokenize --model " + fx("tiny-t2v") + " --prompts " + dir + "/bad.json -o " + dir + "/x.safetensors").code, 2);
}

TEST(dev_forward, text_encoder_clip_xclip_match_fixtures) {
  const std::string dir = tmp_dir("forward");
  CliResult r = run_cli("dev forward --model " + fx("tiny-t2v") + " --component text_encoder --inputs " +
                  fx("parity/text_encoder.safetensors") + " -o " + dir + "/te.safetensors");
  ASSERT_EQ(r.code, 0) << r.out;
  SafetensorsFile want = SafetensorsFile::open(fx("parity/text_encoder.safetensors"));
  SafetensorsFile got = SafetensorsFile::open(dir + "/te.safetensors");
  EXPECT_LT(test::rel_l2(got.tensor("last_hidden_state"), want.tensor("last_hidden_state")), 1e-5);
  EXPECT_LT(test::rel_l2(got.tensor("pooler_output"), want.tensor("pooler_output")), 1e-5);

  r = run_cli("dev forward --model " + fx("tiny-clip") + " --component clip --inputs " + fx("parity/clip.safetensors") +
              " -o " + dir + "/clip.safetensors");
  ASSERT_EQ(r.code, 0) << r.out;
  SafetensorsFile cw = SafetensorsFile::open(fx("parity/clip.safetensors")), cg = SafetensorsFile::open(dir + "/clip.safetensors");
  for (const char* k : {"image_embeds", "text_embeds", "logits_per_image"})
    EXPECT_LT(test::rel_l2(cg.tensor(k), cw.tensor(k)), 1e-5) << k;

  r = run_cli("dev forward --model " + fx("tiny-xclip") + " --component xclip --inputs " + fx("parity/xclip.safetensors") +
              " -o " + dir + "/xclip.safetensors");
  ASSERT_EQ(r.code, 0) << r.out;
  SafetensorsFile xw = SafetensorsFile::open(fx("parity/xclip.safetensors")), xg = SafetensorsFile::open(dir + "/xclip.safetensors");
  for (const char* k : {"video_embeds", "text_embeds", "logits_per_video"})
    EXPECT_LT(test::rel_l2(xg.tensor(k), xw.tensor(k)), 1e-5) << k;
}

TEST(dev_forward, bad_weights_exit_2_listing_every_problem) {
  const std::string dir = tmp_dir("bad_weights");
  fs::copy_file(fx("tiny-t2v/text_encoder/config.json"), dir + "/config.json");
  auto w = safetensors_load_all(fx("tiny-t2v/text_encoder/model.safetensors"));
  w.erase("text_model.final_layer_norm.weight");                                  // missing
  w["text_model.unknown.bias"] = at::zeros({5});                                 // extra
  w["text_model.encoder.layers.1.mlp.fc2.weight"] = at::zeros({32, 63});         // wrong shape
  w["text_model.encoder.layers.0.layer_norm1.bias"] = at::zeros({32}, at::kLong);  // wrong dtype
  safetensors_write(dir + "/model.safetensors", std::vector<std::pair<std::string, at::Tensor>>(w.begin(), w.end()));
  const std::string forward = "dev forward --model " + dir + " --component text_encoder --inputs " +
                              fx("parity/text_encoder.safetensors") + " -o " + dir + "/out.safetensors";
  CliResult r = run_cli(forward);
  EXPECT_EQ(r.code, 2) << r.out;
  for (const char* k : {"missing key 'text_model.final_layer_norm.weight'", "unexpected key 'text_model.unknown.bias'",
                        "'text_model.encoder.layers.1.mlp.fc2.weight': expected shape [32, 64]",
                        "'text_model.encoder.layers.0.layer_norm1.bias': expected dtype F32 [32], file has I64"})
    EXPECT_NE(r.out.find(k), std::string::npos) << k << "\n" << r.out;
  EXPECT_FALSE(fs::exists(dir + "/out.safetensors"));

  // Truncated file.
  std::ifstream in(fx("tiny-t2v/text_encoder/model.safetensors"), std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), {});
  std::ofstream(dir + "/model.safetensors", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  r = run_cli(forward);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("truncated"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("model.safetensors"), std::string::npos) << r.out;

  // A header that lies about one tensor's offsets (the byte range no longer matches its shape).
  std::string lying = bytes;
  const std::string needle = "\"text_model.final_layer_norm.bias\"";
  const size_t at_key = lying.find(needle);
  ASSERT_NE(at_key, std::string::npos);
  const size_t open = lying.find("\"data_offsets\":[", at_key) + 16, comma = lying.find(',', open);
  const std::string begin = lying.substr(open, comma - open);
  std::string shifted = std::to_string(std::stoull(begin) + 4);  // same digit count keeps the header length
  if (shifted.size() != begin.size()) shifted = std::to_string(std::stoull(begin) - 4);
  ASSERT_EQ(shifted.size(), begin.size());
  lying.replace(open, begin.size(), shifted);
  std::ofstream(dir + "/model.safetensors", std::ios::binary) << lying;
  r = run_cli(forward);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("tensor 'text_model.final_layer_norm.bias'"), std::string::npos) << r.out;

  // Missing weights file altogether.
  fs::remove(dir + "/model.safetensors");
  r = run_cli(forward);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("model.safetensors"), std::string::npos) << r.out;
}

TEST(dev_forward, missing_input_tensor_and_unknown_component) {
  const std::string dir = tmp_dir("bad_inputs");
  safetensors_write(dir + "/in.safetensors", {{"not_ids", at::zeros({1, 77}, at::kLong)}});
  CliResult r = run_cli("dev forward --model " + fx("tiny-t2v") + " --component text_encoder --inputs " + dir +
                  "/in.safetensors -o " + dir + "/o.safetensors");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("input_ids"), std::string::npos);
  r = run_cli("dev forward --model " + fx("tiny-t2v") + " --component nope --inputs " + dir + "/in.safetensors -o " + dir +
              "/o.safetensors");
  EXPECT_EQ(r.code, 1) << r.out;
}

TEST(dev_forward, bfloat16_on_cpu_and_float16_needs_cuda) {
  const std::string dir = tmp_dir("dtype");
  const std::string base = "dev forward --model " + fx("tiny-t2v") + " --component text_encoder --inputs " +
                           fx("parity/text_encoder.safetensors") + " -o " + dir + "/te.safetensors";
  CliResult r = run_cli(base + " --dtype bfloat16");
  ASSERT_EQ(r.code, 0) << r.out;
  const at::Tensor got = SafetensorsFile::open(dir + "/te.safetensors").tensor("last_hidden_state");
  EXPECT_EQ(got.scalar_type(), at::kFloat);  // written as float32
  const double e = test::rel_l2(got, SafetensorsFile::open(fx("parity/text_encoder.safetensors")).tensor("last_hidden_state"));
  EXPECT_LT(e, 3e-2);  // bfloat16 compute
  EXPECT_GT(e, 1e-5);  // ... really computed in bfloat16
#if TORCH_VERSION_MAJOR < 2
  r = run_cli(base + " --dtype float16");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("cuda"), std::string::npos) << r.out;
#endif
}
