// XCLIPModel (transformers; microsoft/xclip-base-patch32): per-frame ViT with cross-frame message tokens,
// the multi-frame integration transformer (mit), the video-conditioned prompt generator and the CLIP text
// tower. Module names equal the checkpoint keys (vision_model.encoder.layers.N.message_fc, mit.position_embedding,
// prompts_generator.decoder.N.cross_attn.q_proj, prompts_visual_projection, ...).
#pragma once

#include <string>

#include "aniclipart/models/clip/clip_config.h"
#include "aniclipart/models/clip/clip_layers.h"
#include "aniclipart/models/clip/clip_model.h"
#include "aniclipart/models/text/clip_text_model.h"

namespace aniclipart::models {

/// Vision layer with a message token per frame: message_fc, message_ln, message_attn (attention over the
/// T frames' messages), then the CLIP layer over the patch tokens plus that frame's message token.
class XCLIPVisionEncoderLayerImpl : public torch::nn::Module {
 public:
  XCLIPVisionEncoderLayerImpl(const CLIPLayerDims& d, int64_t num_frames, const at::TensorOptions& opts);
  /// x [B·T, L, D] (frames next to batch, b·T + t) → [B·T, L, D]
  at::Tensor forward(const at::Tensor& x);
  Linear message_fc{nullptr};
  LayerNorm message_ln{nullptr};
  CLIPAttention message_attn{nullptr};
  CLIPAttention self_attn{nullptr};
  LayerNorm layer_norm1{nullptr};
  CLIPMLP mlp{nullptr};
  LayerNorm layer_norm2{nullptr};
  int64_t num_frames;
};
TORCH_MODULE(XCLIPVisionEncoderLayer);

/// `layers.{0..n-1}` of XCLIPVisionEncoderLayer.
class XCLIPVisionEncoderImpl : public torch::nn::Module {
 public:
  XCLIPVisionEncoderImpl(const CLIPVisionConfig& c, const at::TensorOptions& opts);
  /// x [B·T, L, D] → [B·T, L, D]
  at::Tensor forward(const at::Tensor& x);
  torch::nn::ModuleList layers;
};
TORCH_MODULE(XCLIPVisionEncoder);

/// embeddings → pre_layernorm → cross-frame layers → post_layernorm on CLS.
class XCLIPVisionTransformerImpl : public torch::nn::Module {
 public:
  XCLIPVisionTransformerImpl(const CLIPVisionConfig& c, const at::TensorOptions& opts);
  /// pixel_values [B·T, C, S, S] → last_hidden_state [B·T, 1 + g², D], pooler_output [B·T, D]
  CLIPVisionOutput forward(const at::Tensor& pixel_values);
  CLIPVisionEmbeddings embeddings{nullptr};
  LayerNorm pre_layernorm{nullptr};
  XCLIPVisionEncoder encoder{nullptr};
  LayerNorm post_layernorm{nullptr};
};
TORCH_MODULE(XCLIPVisionTransformer);

/// mit: position_embedding [1, T, P] and a CLIP encoder on the per-frame embeddings; mean over frames.
class XCLIPMultiframeIntegrationTransformerImpl : public torch::nn::Module {
 public:
  XCLIPMultiframeIntegrationTransformerImpl(const CLIPVisionConfig& c, const at::TensorOptions& opts);
  /// frames [B, T, P] → pooled [B, P] = mean_t(encoder(frames + pos) + frames)
  at::Tensor forward(const at::Tensor& frames);
  at::Tensor position_embedding;
  CLIPEncoder encoder{nullptr};
};
TORCH_MODULE(XCLIPMultiframeIntegrationTransformer);

/// Multi-head cross attention: q_proj, k_proj, v_proj (no bias), proj (bias), all [P, P].
class XCLIPCrossAttentionImpl : public torch::nn::Module {
 public:
  XCLIPCrossAttentionImpl(int64_t dim, int64_t heads, const at::TensorOptions& opts);
  /// queries [B, K, P], keys/values [B, M, P] → [B, K, P]
  at::Tensor forward(const at::Tensor& queries, const at::Tensor& keys, const at::Tensor& values);
  Linear q_proj{nullptr}, k_proj{nullptr}, v_proj{nullptr}, proj{nullptr};
  int64_t heads;
};
TORCH_MODULE(XCLIPCrossAttention);

/// Prompt generator layer: cross_attn, norm1, norm3, mlp.0 (P→4P), [mlp.1 activation, mlp.2 dropout], mlp.3 (4P→P).
class PromptGeneratorLayerImpl : public torch::nn::Module {
 public:
  PromptGeneratorLayerImpl(const XCLIPConfig& c, const at::TensorOptions& opts);
  /// text [B, K, P], visual [B, M, P] → [B, K, P]
  at::Tensor forward(const at::Tensor& text, const at::Tensor& visual);
  XCLIPCrossAttention cross_attn{nullptr};
  LayerNorm norm1{nullptr}, norm3{nullptr};
  Linear mlp0{nullptr}, mlp3{nullptr};  // registered as mlp.0 and mlp.3
  Activation act;
};
TORCH_MODULE(PromptGeneratorLayer);

/// prompts_generator: alpha [P], layernorm, decoder.{0..n-1}; returns alpha · decoder(text, layernorm(visual)).
class XCLIPPromptGeneratorImpl : public torch::nn::Module {
 public:
  XCLIPPromptGeneratorImpl(const XCLIPConfig& c, const at::TensorOptions& opts);
  /// text [B, K, P], visual [B, M, P] → [B, K, P]
  at::Tensor forward(const at::Tensor& text, const at::Tensor& visual);
  at::Tensor alpha;
  LayerNorm layernorm{nullptr};
  torch::nn::ModuleList decoder;
};
TORCH_MODULE(XCLIPPromptGenerator);

/// Everything XCLIPModel.forward returns (embeds L2-normalised).
struct XCLIPOutput {
  at::Tensor video_embeds;      ///< [B, P]
  at::Tensor text_embeds;       ///< [B, K, P] video-conditioned text embeddings
  at::Tensor logits_per_video;  ///< [B, K]
  at::Tensor logits_per_text;   ///< [K, B]
  at::Tensor mit_pooled;        ///< [B, P] video features (unnormalised)
  at::Tensor vision_last_hidden_state;  ///< [B·T, 1 + g², Dv]
  at::Tensor text_last_hidden_state;    ///< [K, L, Dt]
};

class XCLIPModelImpl : public torch::nn::Module {
 public:
  XCLIPModelImpl(const XCLIPConfig& c, const ModelOptions& o = {});
  /// pixel_values [B, T, 3, S, S] (T = num_frames) → video features [B, P] (unnormalised; get_video_features).
  at::Tensor get_video_features(const at::Tensor& pixel_values);
  /// input_ids [K, L] → text features [K, P] (not video-conditioned; get_text_features).
  at::Tensor get_text_features(const at::Tensor& input_ids, const at::Tensor& attention_mask = {});
  /// pixel_values [B, T, 3, S, S], input_ids [K, L], attention_mask [K, L] or undefined.
  XCLIPOutput forward(const at::Tensor& pixel_values, const at::Tensor& input_ids, const at::Tensor& attention_mask = {});

  at::Tensor logit_scale;                ///< 0-d
  at::Tensor prompts_visual_projection;  ///< [Dv, P]
  CLIPTextTransformer text_model{nullptr};
  XCLIPVisionTransformer vision_model{nullptr};
  Linear visual_projection{nullptr}, text_projection{nullptr};
  LayerNorm prompts_visual_layernorm{nullptr};
  XCLIPMultiframeIntegrationTransformer mit{nullptr};
  XCLIPPromptGenerator prompts_generator{nullptr};
  XCLIPConfig config;
  ModelOptions options;
};
TORCH_MODULE(XCLIPModel);

/// Builds an XCLIPModel from `dir`/config.json and loads `dir`/model[.variant].safetensors.
XCLIPModel load_xclip_model(const std::string& dir, const ModelOptions& o = {}, const std::string& variant = "");

}  // namespace aniclipart::models
