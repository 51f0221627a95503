// CLIP tokenizer: exact ids on every fixture prompt (transformers' slow CLIPTokenizer without ftfy).
#include "aniclipart/models/text/clip_tokenizer.h"

#include <ATen/ATen.h>
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "aniclipart/core/error.h"
#include "aniclipart/models/io/safetensors.h"
#include "test_paths.h"

using namespace aniclipart;
using namespace aniclipart::models;

namespace {

const CLIPTokenizer& t2v_tokenizer() {
  static const CLIPTokenizer t = CLIPTokenizer::load(test::shared_path("fixtures/tiny-t2v/tokenizer"));
  return t;
}

nlohmann::json token_fixture() {
  std::ifstream in(test::shared_path("fixtures/parity/tokens.json"));
  return nlohmann::json::parse(in);
}

}  // namespace

TEST(CLIPTokenizer, load_reads_t2v_special_tokens_with_pad_quirk) {
  const CLIPTokenizer& t = t2v_tokenizer();
  EXPECT_EQ(t.vocab_size(), 49408u);
  EXPECT_EQ(t.bos_id(), 49406);
  EXPECT_EQ(t.eos_id(), 49407);
  EXPECT_EQ(t.pad_id(), 0);  // special_tokens_map.json "!" wins over tokenizer_config.json
  EXPECT_EQ(t.model_max_length(), 77);
  const CLIPTokenizer clip = CLIPTokenizer::load(test::shared_path("fixtures/tiny-clip"));
  EXPECT_EQ(clip.pad_id(), 49407);
}

TEST(CLIPTokenizer, encode_batch_matches_every_fixture_prompt) {
  const nlohmann::json fx = token_fixture();
  const at::Tensor want = SafetensorsFile::open(test::shared_path("fixtures/parity/tokens.safetensors")).tensor("input_ids");
  const at::Tensor want_mask =
      SafetensorsFile::open(test::shared_path("fixtures/parity/tokens.safetensors")).tensor("attention_mask");
  std::vector<std::string> prompts;
  for (const auto& row : fx["prompts"]) prompts.push_back(row["prompt"].get<std::string>());
  ASSERT_EQ(prompts.size(), 30u);
  const TokenBatch b = t2v_tokenizer().encode_batch(prompts);
  ASSERT_EQ(b.input_ids.sizes(), want.sizes());
  for (size_t i = 0; i < prompts.size(); ++i) {
    EXPECT_TRUE(at::equal(b.input_ids[i], want[i])) << "prompt " << i << " " << prompts[i] << "\n got  " << b.input_ids[i]
                                                    << "\n want " << want[i];
    EXPECT_TRUE(at::equal(b.attention_mask[i], want_mask[i])) << "mask of prompt " << i;
  }
}

TEST(CLIPTokenizer, encode_matches_untruncated_ids_and_bpe_tokens) {
  const nlohmann::json fx = token_fixture();
  for (const auto& row : fx["prompts"]) {
    const std::string p = row["prompt"].get<std::string>();
    std::vector<int64_t> want = row["full_ids_untruncated"].get<std::vector<int64_t>>();
    std::vector<int64_t> got = t2v_tokenizer().encode(p);
    got.insert(got.begin(), 49406);
    got.push_back(49407);
    EXPECT_EQ(got, want) << p;
    std::vector<std::string> toks = t2v_tokenizer().tokenize(p);
    toks.insert(toks.begin(), "<|startoftext|>");
    toks.push_back("<|endoftext|>");
    EXPECT_EQ(toks, row["bpe_tokens"].get<std::vector<std::string>>()) << p;
  }
}

TEST(CLIPTokenizer, encode_batch_handles_empty_prompt_and_truncation) {
  std::string long_prompt;
  for (int i = 0; i < 100; ++i) long_prompt += "cat ";
  const TokenBatch b = t2v_tokenizer().encode_batch({"", long_prompt});
  EXPECT_EQ(b.input_ids[0][0].item<int64_t>(), 49406);
  EXPECT_EQ(b.input_ids[0][1].item<int64_t>(), 49407);
  EXPECT_EQ(b.input_ids[0].slice(0, 2).sum().item<int64_t>(), 0);
  EXPECT_EQ(b.attention_mask[0].sum().item<int64_t>(), 2);
  EXPECT_EQ(b.input_ids[1][76].item<int64_t>(), 49407);
  EXPECT_EQ(b.input_ids[1][75].item<int64_t>(), t2v_tokenizer().encode("cat")[0]);
  EXPECT_EQ(b.attention_mask[1].sum().item<int64_t>(), 77);
}

TEST(CLIPTokenizer, encode_batch_pads_to_longest_like_the_clip_fixture) {
  const CLIPTokenizer clip = CLIPTokenizer::load(test::shared_path("fixtures/tiny-clip"));
  SafetensorsFile f = SafetensorsFile::open(test::shared_path("fixtures/parity/clip.safetensors"));
  const TokenBatch b = clip.encode_batch(
      {"a photo of a cat", "a dog playing guitar on the beach!", "Two people dancing in the rain, 4k"}, 0, true);
  EXPECT_TRUE(at::equal(b.input_ids, f.tensor("input_ids"))) << b.input_ids << f.tensor("input_ids");
  EXPECT_TRUE(at::equal(b.attention_mask, f.tensor("attention_mask")));
}

TEST(CLIPTokenizer, load_rejects_missing_files) {
  EXPECT_THROW(CLIPTokenizer::load(test::temp_dir() + "/no_such_tokenizer_dir"), Error);
}
