// The CLIP byte-level BPE tokenizer, exactly as transformers' slow CLIPTokenizer without ftfy
// (the reference environment of text-to-video-ms-1.7b): BasicTokenizer clean-up (control characters removed,
// whitespace normalised, spaces around CJK ideographs, NFC, lower case), the CLIP regex pre-split, byte-level
// BPE with "</w>" word ends, special tokens split out first (including the pad token: for T2V that is "!" =
// id 0, so every "!" in a prompt becomes id 0), then [bos] + ids + [eos], truncation and padding.
#pragma once

#include <ATen/core/Tensor.h>

#include <cstdint>
#include <map>
#include <string>
#include <unordered_map>
#include <vector>

namespace aniclipart::models {

/// Token ids and mask of a batch of prompts.
struct TokenBatch {
  at::Tensor input_ids;       ///< [N, L] int64, CPU
  at::Tensor attention_mask;  ///< [N, L] int64, CPU: 1 for real tokens (bos, text, eos), 0 for padding
};

class CLIPTokenizer {
 public:
  /// Loads `dir`/vocab.json and `dir`/merges.txt, plus tokenizer_config.json and special_tokens_map.json when
  /// present (special_tokens_map.json wins, as in transformers). Throws Error(BadInput) naming the file for
  /// a missing or malformed file or a special token absent from the vocabulary.
  static CLIPTokenizer load(const std::string& dir);

  /// Text → ids without bos/eos, untruncated.
  std::vector<int64_t> encode(const std::string& text) const;
  /// Text → BPE token strings (byte-unicode form, "</w>" ends), special tokens as their content.
  std::vector<std::string> tokenize(const std::string& text) const;

  /// Batch encoding as `tokenizer(prompts, padding=..., max_length=max_length, truncation=True)`:
  /// [bos] + ids[:max_length-2] + [eos], right-padded with pad_id() to `max_length` (pad_to_longest=false)
  /// or to the longest sequence (pad_to_longest=true). max_length ≤ 0 means model_max_length().
  TokenBatch encode_batch(const std::vector<std::string>& prompts, int64_t max_length = 0,
                          bool pad_to_longest = false) const;

  int64_t bos_id() const { return bos_id_; }
  int64_t eos_id() const { return eos_id_; }
  int64_t pad_id() const { return pad_id_; }
  int64_t unk_id() const { return unk_id_; }
  int64_t model_max_length() const { return model_max_length_; }
  size_t vocab_size() const { return vocab_.size(); }

 private:
  std::vector<std::string> bpe(const std::string& word) const;
  std::vector<std::string> tokenize_plain(const std::string& text) const;

  std::unordered_map<std::string, int64_t> vocab_;
  std::unordered_map<std::string, int> merge_rank_;  // "a b" → rank
  std::vector<std::string> byte_unicode_;            // byte → its UTF-8 symbol
  std::vector<std::string> specials_;                // split out before BPE, longest first
  int64_t bos_id_ = 49406, eos_id_ = 49407, pad_id_ = 49407, unk_id_ = 49407;
  int64_t model_max_length_ = 77;
};

}  // namespace aniclipart::models
