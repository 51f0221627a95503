// CLIPModel (transformers; openai/clip-vit-base-patch32): vision tower, text tower, projections and
// logit_scale, with module names equal to the checkpoint keys (vision_model.embeddings.class_embedding,
// vision_model.pre_layrnorm [sic], visual_projection.weight, text_projection.weight, logit_scale, ...).
#pragma once

#include <string>

#include "aniclipart/models/clip/clip_config.h"
#include "aniclipart/models/clip/clip_layers.h"
#include "aniclipart/models/text/clip_text_model.h"

namespace aniclipart::models {

/// class_embedding [D], patch_embedding (Conv2d C→D, kernel = stride = patch, no bias),
/// position_embedding [(image/patch)² + 1, D].
class CLIPVisionEmbeddingsImpl : public torch::nn::Module {
 public:
  CLIPVisionEmbeddingsImpl(const CLIPVisionConfig& c, const at::TensorOptions& opts);
  /// pixel_values [N, C, S, S] (S = image_size) → [N, 1 + (S/patch)², D]
  at::Tensor forward(const at::Tensor& pixel_values);
  at::Tensor class_embedding;
  Conv2d patch_embedding{nullptr};
  Embedding position_embedding{nullptr};
  int64_t image_size;
};
TORCH_MODULE(CLIPVisionEmbeddings);

/// Output of a vision tower.
struct CLIPVisionOutput {
  at::Tensor last_hidden_state;  ///< [N, 1 + patches, D] encoder output (before post_layernorm)
  at::Tensor pooler_output;      ///< [N, D] post_layernorm(last_hidden_state[:, 0])
};

/// embeddings → pre_layrnorm → encoder → post_layernorm on the CLS token.
class CLIPVisionTransformerImpl : public torch::nn::Module {
 public:
  CLIPVisionTransformerImpl(const CLIPVisionConfig& c, const at::TensorOptions& opts);
  /// pixel_values [N, C, S, S] float (moved to the model's device/dtype).
  CLIPVisionOutput forward(const at::Tensor& pixel_values);
  CLIPVisionEmbeddings embeddings{nullptr};
  LayerNorm pre_layrnorm{nullptr};
  CLIPEncoder encoder{nullptr};
  LayerNorm post_layernorm{nullptr};
};
TORCH_MODULE(CLIPVisionTransformer);

/// Everything CLIPModel.forward returns (embeds L2-normalised).
struct CLIPOutput {
  at::Tensor image_features;    ///< [N, P] visual_projection(pooled), unnormalised
  at::Tensor text_features;     ///< [T, P] text_projection(pooled), unnormalised
  at::Tensor image_embeds;      ///< [N, P]
  at::Tensor text_embeds;       ///< [T, P]
  at::Tensor logits_per_image;  ///< [N, T] exp(logit_scale) · cos
  at::Tensor logits_per_text;   ///< [T, N]
  at::Tensor vision_last_hidden_state;  ///< [N, 1 + patches, Dv]
  at::Tensor text_last_hidden_state;    ///< [T, L, Dt]
};

class CLIPModelImpl : public torch::nn::Module {
 public:
  CLIPModelImpl(const CLIPConfig& c, const ModelOptions& o = {});
  /// pixel_values [N, 3, S, S] float → [N, P] image features (unnormalised).
  at::Tensor get_image_features(const at::Tensor& pixel_values);
  /// input_ids [T, L] int64, attention_mask [T, L] or undefined → [T, P] text features (unnormalised).
  at::Tensor get_text_features(const at::Tensor& input_ids, const at::Tensor& attention_mask = {});
  /// Both towers and the similarity logits.
  CLIPOutput forward(const at::Tensor& pixel_values, const at::Tensor& input_ids, const at::Tensor& attention_mask = {});

  at::Tensor logit_scale;  ///< 0-d
  CLIPTextTransformer text_model{nullptr};
  CLIPVisionTransformer vision_model{nullptr};
  Linear visual_projection{nullptr}, text_projection{nullptr};
  CLIPConfig config;
  ModelOptions options;
};
TORCH_MODULE(CLIPModel);

/// Builds a CLIPModel from `dir`/config.json and loads `dir`/model[.variant].safetensors (position_ids ignored).
CLIPModel load_clip_model(const std::string& dir, const ModelOptions& o = {}, const std::string& variant = "");

/// L2-normalises the last dimension: x / ‖x‖₂.
at::Tensor l2_normalize(const at::Tensor& x);

}  // namespace aniclipart::models
