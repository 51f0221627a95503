// CLIPTextModel (transformers), the text encoder of text-to-video-ms-1.7b and the text tower of CLIP /
// X-CLIP. Module tree = checkpoint keys: text_model.embeddings.{token,position}_embedding.weight,
// text_model.encoder.layers.N.{self_attn.{q,k,v,out}_proj, layer_norm1, mlp.fc1, mlp.fc2, layer_norm2},
// text_model.final_layer_norm.
#pragma once

#include <string>

#include "aniclipart/models/clip/clip_config.h"
#include "aniclipart/models/clip/clip_layers.h"
#include "aniclipart/models/io/weights.h"

namespace aniclipart::models {

/// Outputs of the text transformer.
struct CLIPTextOutput {
  at::Tensor last_hidden_state;  ///< [B, L, D] after final_layer_norm (T2V's encoder_hidden_states)
  at::Tensor pooler_output;      ///< [B, D] hidden state at the eos position (argmax(ids) for legacy eos id 2)
};

/// token_embedding [V, D], position_embedding [P, D].
class CLIPTextEmbeddingsImpl : public torch::nn::Module {
 public:
  CLIPTextEmbeddingsImpl(const CLIPTextConfig& c, const at::TensorOptions& opts);
  /// ids [B, L] int64 (L ≤ P) → [B, L, D]
  at::Tensor forward(const at::Tensor& ids);
  Embedding token_embedding{nullptr}, position_embedding{nullptr};
};
TORCH_MODULE(CLIPTextEmbeddings);

/// embeddings → causal encoder → final_layer_norm → pooled.
class CLIPTextTransformerImpl : public torch::nn::Module {
 public:
  CLIPTextTransformerImpl(const CLIPTextConfig& c, const at::TensorOptions& opts);
  /// input_ids [B, L] int64 (any device; moved to the model's), attention_mask [B, L] (1 keep, 0 pad) or
  /// undefined (causal mask only, as the T2V pipeline calls it). Outputs in the model's dtype/device.
  CLIPTextOutput forward(const at::Tensor& input_ids, const at::Tensor& attention_mask = {});
  CLIPTextEmbeddings embeddings{nullptr};
  CLIPEncoder encoder{nullptr};
  LayerNorm final_layer_norm{nullptr};
  CLIPTextConfig config;
};
TORCH_MODULE(CLIPTextTransformer);

/// CLIPTextModel: just `text_model`.
class CLIPTextModelImpl : public torch::nn::Module {
 public:
  CLIPTextModelImpl(const CLIPTextConfig& c, const ModelOptions& o = {});
  /// See CLIPTextTransformerImpl::forward.
  CLIPTextOutput forward(const at::Tensor& input_ids, const at::Tensor& attention_mask = {});
  CLIPTextTransformer text_model{nullptr};
  ModelOptions options;
};
TORCH_MODULE(CLIPTextModel);

/// Checkpoint keys that CLIP-family checkpoints may carry without a module counterpart
/// (`*.embeddings.position_ids`, saved by transformers < 4.31).
WeightLoadOptions clip_weight_load_options();

/// Builds a CLIPTextModel from `dir`/config.json and loads `dir`/model[.variant].safetensors (or its sharded
/// index; fp16/bf16 weights are converted to `o.dtype`). Throws Error(BadInput) for missing files, bad
/// config or mismatched weights (every problem listed).
CLIPTextModel load_clip_text_model(const std::string& dir, const ModelOptions& o = {}, const std::string& variant = "");

}  // namespace aniclipart::models
