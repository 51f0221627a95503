// Checkpoint weights: an index over one or several (sharded) safetensors files, and a strict loader that
// fills a torch::nn::Module whose parameter/buffer names equal the checkpoint keys.
#pragma once

#include <ATen/core/Tensor.h>

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "aniclipart/models/io/safetensors.h"

namespace torch::nn {
class Module;
}

namespace aniclipart::models {

/// name → tensor over one `.safetensors` file or every shard listed by a `*.safetensors.index.json`.
class WeightIndex {
 public:
  WeightIndex() = default;
  /// Opens `path`: a `.safetensors` file, or a `.safetensors.index.json` whose "weight_map" names the shards
  /// (relative to the index file). Every shard is validated; a key claimed by two shards, a shard that lacks a
  /// key the index assigns to it, or a missing shard are reported together in one Error(BadInput).
  static WeightIndex open(const std::string& path);

  /// The file (or index) this was opened from.
  const std::string& path() const { return path_; }
  /// All keys, sorted.
  std::vector<std::string> keys() const;
  bool contains(const std::string& key) const { return where_.count(key) != 0; }
  /// Header entry of `key` (dtype, shape); throws Error(BadInput) if absent.
  const TensorInfo& info(const std::string& key) const;
  /// The shard file that holds `key`.
  const std::string& file_of(const std::string& key) const;
  /// `key` as a zero-copy CPU tensor of the checkpoint dtype; throws Error(BadInput) if absent.
  at::Tensor tensor(const std::string& key) const;

 private:
  std::string path_;
  std::vector<SafetensorsFile> files_;
  std::map<std::string, std::pair<size_t, const TensorInfo*>> where_;  // key → (file index, entry)
};

/// Finds the weights of one model folder: `<stem>.safetensors` or `<stem>.safetensors.index.json`, or with a
/// variant `<stem>.<variant>.safetensors` (/.index.json). Without a variant, when no plain file exists, falls
/// back to the `fp16` variant (the text encoder of text-to-video-ms-1.7b may ship only that). Throws
/// Error(BadInput) listing every file name tried (and noting `.bin` pickles, which are not supported).
/// `stem` is "model" (transformers) or "diffusion_pytorch_model" (diffusers).
std::string find_weights_file(const std::string& dir, const std::string& stem, const std::string& variant = "");

/// How checkpoint keys relate to module keys. The model class owns its alias table and ignorable keys; the
/// loader only applies them.
struct WeightLoadOptions {
  /// Maps a checkpoint key to the module key (legacy aliases, e.g. VAE "…attentions.0.query.weight" →
  /// "…attentions.0.to_q.weight"). Return the key unchanged when no alias applies. Empty = identity.
  std::function<std::string(const std::string&)> rename;
  /// Checkpoint keys (after rename) that may be present without a module counterpart and are skipped, e.g.
  /// "text_model.embeddings.position_ids". An entry starting with '*' matches as a suffix ("*.position_ids").
  std::vector<std::string> ignore;
  /// Module keys that may be absent from the checkpoint (they keep their current value).
  std::vector<std::string> optional;
};

/// What load_weights did.
struct WeightLoadReport {
  size_t loaded = 0;                 ///< module tensors filled
  std::vector<std::string> ignored;  ///< checkpoint keys skipped by `ignore`
  std::vector<std::string> renamed;  ///< "old -> new" for every key `rename` changed
};

/// Copies every checkpoint tensor into the module tensor of the same name (module.named_parameters() and
/// module.named_buffers()), converting dtype (F16/BF16/F32/F64 → the module tensor's dtype) and device.
/// Shapes must match exactly (a 0-d parameter accepts a 1-element checkpoint tensor). All missing,
/// unexpected, mis-shaped and wrongly typed (integer vs floating) keys are reported in one Error(BadInput)
/// naming the file, each key, the expected and the actual shape/dtype. Nothing is partially reported.
WeightLoadReport load_weights(torch::nn::Module& module, const WeightIndex& weights,
                              const WeightLoadOptions& options = {});

/// Every parameter and buffer of `module` as key → shape, in named_parameters()/named_buffers() order.
std::vector<std::pair<std::string, std::vector<int64_t>>> module_key_shapes(const torch::nn::Module& module);

}  // namespace aniclipart::models
