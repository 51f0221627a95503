// XCLIPModel: cross-frame vision encoder, MIT, prompt generator, similarity.
#include "aniclipart/models/clip/xclip_model.h"

#include <ATen/ATen.h>

#include <cmath>
#include <filesystem>

#include "aniclipart/core/error.h"
#include "aniclipart/models/io/model_resolve.h"

namespace aniclipart::models {

XCLIPVisionEncoderLayerImpl::XCLIPVisionEncoderLayerImpl(const CLIPLayerDims& d, int64_t frames,
                                                         const at::TensorOptions& opts)
    : num_frames(frames) {
  message_fc = register_module("message_fc", Linear(d.hidden, d.hidden, true, opts));
  message_ln = register_module("message_ln", LayerNorm(d.hidden, d.eps, opts));
  message_attn = register_module("message_attn", CLIPAttention(d.hidden, d.heads, opts));
  self_attn = register_module("self_attn", CLIPAttention(d.hidden, d.heads, opts));
  layer_norm1 = register_module("layer_norm1", LayerNorm(d.hidden, d.eps, opts));
  mlp = register_module("mlp", CLIPMLP(d, opts));
  layer_norm2 = register_module("layer_norm2", LayerNorm(d.hidden, d.eps, opts));
}

at::Tensor XCLIPVisionEncoderLayerImpl::forward(const at::Tensor& x) {
  const int64_t BT = x.size(0), L = x.size(1), D = x.size(2), B = BT / num_frames;
  at::Tensor msg = message_fc->forward(x.select(1, 0)).view({B, num_frames, D});   // [B, T, D]
  msg = msg + message_attn->forward(message_ln->forward(msg));                      // [B, T, D]
  at::Tensor h = at::cat({x, msg.reshape({BT, 1, D})}, 1);                          // [B·T, L + 1, D]
  h = h + self_attn->forward(layer_norm1->forward(h));                              // [B·T, L + 1, D]
  h = h.slice(1, 0, L);                                                             // [B·T, L, D]
  return h + mlp->forward(layer_norm2->forward(h));                                 // [B·T, L, D]
}

XCLIPVisionEncoderImpl::XCLIPVisionEncoderImpl(const CLIPVisionConfig& c, const at::TensorOptions& opts) {
  CLIPLayerDims d{c.hidden_size, c.intermediate_size, c.num_attention_heads, c.layer_norm_eps,
                  parse_activation(c.hidden_act, "vision config")};
  layers = register_module("layers", torch::nn::ModuleList());
  for (int64_t i = 0; i < c.num_hidden_layers; ++i) layers->push_back(XCLIPVisionEncoderLayer(d, c.num_frames, opts));
}

at::Tensor XCLIPVisionEncoderImpl::forward(const at::Tensor& x) {
  at::Tensor h = x;                                                                           // [B·T, L, D]
  for (const auto& layer : *layers) h = layer->as<XCLIPVisionEncoderLayerImpl>()->forward(h);  // [B·T, L, D]
  return h;
}

XCLIPVisionTransformerImpl::XCLIPVisionTransformerImpl(const CLIPVisionConfig& c, const at::TensorOptions& opts) {
  embeddings = register_module("embeddings", CLIPVisionEmbeddings(c, opts));
  pre_layernorm = register_module("pre_layernorm", LayerNorm(c.hidden_size, c.layer_norm_eps, opts));
  encoder = register_module("encoder", XCLIPVisionEncoder(c, opts));
  post_layernorm = register_module("post_layernorm", LayerNorm(c.hidden_size, c.layer_norm_eps, opts));
}

CLIPVisionOutput XCLIPVisionTransformerImpl::forward(const at::Tensor& pixel_values) {
  at::Tensor h = pre_layernorm->forward(embeddings->forward(pixel_values));  // [B·T, 1 + g², D]
  h = encoder->forward(h);                                                    // [B·T, 1 + g², D]
  return {h, post_layernorm->forward(h.select(1, 0))};                        // [B·T, 1 + g², D], [B·T, D]
}

XCLIPMultiframeIntegrationTransformerImpl::XCLIPMultiframeIntegrationTransformerImpl(const CLIPVisionConfig& c,
                                                                                     const at::TensorOptions& opts) {
  CLIPLayerDims d{c.mit_hidden_size, c.mit_intermediate_size, c.mit_num_attention_heads, c.layer_norm_eps,
                  parse_activation(c.hidden_act, "vision config")};
  position_embedding = register_parameter("position_embedding", at::empty({1, c.num_frames, c.mit_hidden_size}, opts));
  encoder = register_module("encoder", CLIPEncoder(d, c.mit_num_hidden_layers, opts));
}

at::Tensor XCLIPMultiframeIntegrationTransformerImpl::forward(const at::Tensor& frames) {
  const at::Tensor h = encoder->forward(frames + position_embedding);  // [B, T, P]
  return (h + frames).mean(1);                                         // [B, P]
}

XCLIPCrossAttentionImpl::XCLIPCrossAttentionImpl(int64_t dim, int64_t heads_, const at::TensorOptions& opts)
    : heads(heads_) {
  q_proj = register_module("q_proj", Linear(dim, dim, false, opts));
  k_proj = register_module("k_proj", Linear(dim, dim, false, opts));
  v_proj = register_module("v_proj", Linear(dim, dim, false, opts));
  proj = register_module("proj", Linear(dim, dim, true, opts));
}

at::Tensor XCLIPCrossAttentionImpl::forward(const at::Tensor& queries, const at::Tensor& keys, const at::Tensor& values) {
  const int64_t B = queries.size(0), K = queries.size(1), M = keys.size(1), P = queries.size(2), d = P / heads;
  const at::Tensor q = q_proj->forward(queries).view({B, K, heads, d}).transpose(1, 2);   // [B, H, K, d]
  const at::Tensor k = k_proj->forward(keys).view({B, M, heads, d}).transpose(1, 2);      // [B, H, M, d]
  const at::Tensor v = v_proj->forward(values).view({B, M, heads, d}).transpose(1, 2);    // [B, H, M, d]
  const at::Tensor o = attention(q, k, v, {}, 1.0 / std::sqrt(static_cast<double>(d)));  // [B, H, K, d]
  return proj->forward(o.transpose(1, 2).reshape({B, K, P}));                             // [B, K, P]
}

PromptGeneratorLayerImpl::PromptGeneratorLayerImpl(const XCLIPConfig& c, const at::TensorOptions& opts)
    : act(parse_activation(c.prompt_hidden_act, "prompt_hidden_act")) {
  const int64_t P = c.projection_dim;
  cross_attn = register_module("cross_attn", XCLIPCrossAttention(P, c.prompt_num_attention_heads, opts));
  norm1 = register_module("norm1", LayerNorm(P, c.text.layer_norm_eps, opts));
  norm3 = register_module("norm3", LayerNorm(P, c.text.layer_norm_eps, opts));
  auto mlp = register_module("mlp", std::make_shared<torch::nn::Module>());
  mlp0 = mlp->register_module("0", Linear(P, 4 * P, true, opts));  // mlp.1 = activation, mlp.2 = dropout
  mlp3 = mlp->register_module("3", Linear(4 * P, P, true, opts));
}

at::Tensor PromptGeneratorLayerImpl::forward(const at::Tensor& text, const at::Tensor& visual) {
  at::Tensor x = text + cross_attn->forward(norm1->forward(text), visual, visual);  // [B, K, P]
  return x + mlp3->forward(apply_activation(mlp0->forward(norm3->forward(x)), act));  // [B, K, P]
}

XCLIPPromptGeneratorImpl::XCLIPPromptGeneratorImpl(const XCLIPConfig& c, const at::TensorOptions& opts) {
  alpha = register_parameter("alpha", at::empty({c.projection_dim}, opts));
  layernorm = register_module("layernorm", LayerNorm(c.projection_dim, c.vision.layer_norm_eps, opts));
  decoder = register_module("decoder", torch::nn::ModuleList());
  for (int64_t i = 0; i < c.prompt_layers; ++i) decoder->push_back(PromptGeneratorLayer(c, opts));
}

at::Tensor XCLIPPromptGeneratorImpl::forward(const at::Tensor& text, const at::Tensor& visual_in) {
  const at::Tensor visual = layernorm->forward(visual_in);                                        // [B, M, P]
  at::Tensor t = text;                                                                             // [B, K, P]
  for (const auto& layer : *decoder) t = layer->as<PromptGeneratorLayerImpl>()->forward(t, visual);  // [B, K, P]
  return alpha * t;                                                                                // [B, K, P]
}

XCLIPModelImpl::XCLIPModelImpl(const XCLIPConfig& c, const ModelOptions& o) : config(c), options(o) {
  const at::TensorOptions opts = o.tensor_options();
  text_model = register_module("text_model", CLIPTextTransformer(c.text, opts));
  vision_model = register_module("vision_model", XCLIPVisionTransformer(c.vision, opts));
  visual_projection = register_module("visual_projection", Linear(c.vision.hidden_size, c.projection_dim, false, opts));
  text_projection = register_module("text_projection", Linear(c.text.hidden_size, c.projection_dim, false, opts));
  logit_scale = register_parameter("logit_scale", at::empty({}, opts));
  prompts_visual_layernorm =
      register_module("prompts_visual_layernorm", LayerNorm(c.vision.hidden_size, c.vision.layer_norm_eps, opts));
  prompts_visual_projection =
      register_parameter("prompts_visual_projection", at::empty({c.vision.hidden_size, c.projection_dim}, opts));
  mit = register_module("mit", XCLIPMultiframeIntegrationTransformer(c.vision, opts));
  prompts_generator = register_module("prompts_generator", XCLIPPromptGenerator(c, opts));
}

namespace {
void check_video(const at::Tensor& pixel_values, int64_t frames) {
  ANICLIPART_CHECK(pixel_values.dim() == 5 && pixel_values.size(1) == frames,
                   "pixel_values must have shape [B, ", frames, " frames, 3, H, W], got ", pixel_values.sizes());
}
}  // namespace

at::Tensor XCLIPModelImpl::get_video_features(const at::Tensor& pixel_values) {
  check_video(pixel_values, config.vision.num_frames);
  const int64_t B = pixel_values.size(0), T = pixel_values.size(1);
  const CLIPVisionOutput v = vision_model->forward(pixel_values.flatten(0, 1));    // [B·T, 1+g², Dv], [B·T, Dv]
  return mit->forward(visual_projection->forward(v.pooler_output).view({B, T, -1}));  // [B, P]
}

at::Tensor XCLIPModelImpl::get_text_features(const at::Tensor& input_ids, const at::Tensor& attention_mask) {
  return text_projection->forward(text_model->forward(input_ids, attention_mask).pooler_output);  // [K, P]
}

XCLIPOutput XCLIPModelImpl::forward(const at::Tensor& pixel_values, const at::Tensor& input_ids,
                                    const at::Tensor& attention_mask) {
  check_video(pixel_values, config.vision.num_frames);
  XCLIPOutput out;
  const int64_t B = pixel_values.size(0), T = pixel_values.size(1), P = config.projection_dim;
  const CLIPVisionOutput v = vision_model->forward(pixel_values.flatten(0, 1));       // [B·T, 1+g², Dv], [B·T, Dv]
  out.vision_last_hidden_state = v.last_hidden_state;
  const at::Tensor cls = visual_projection->forward(v.pooler_output).view({B, T, P});  // [B, T, P]
  out.mit_pooled = mit->forward(cls);                                                  // [B, P]
  at::Tensor img = prompts_visual_layernorm->forward(v.last_hidden_state.slice(1, 1));  // [B·T, g², Dv]
  img = at::matmul(img, prompts_visual_projection);                                    // [B·T, g², P]
  img = img.view({B, T, -1, P}).mean(1);                                               // [B, g², P]
  const CLIPTextOutput t = text_model->forward(input_ids, attention_mask);             // [K, L, Dt], [K, Dt]
  out.text_last_hidden_state = t.last_hidden_state;
  const at::Tensor text = text_projection->forward(t.pooler_output);                   // [K, P]
  at::Tensor text_b = text.unsqueeze(0).expand({B, text.size(0), P});                  // [B, K, P]
  text_b = text_b + prompts_generator->forward(text_b, img);                           // [B, K, P]
  out.video_embeds = l2_normalize(out.mit_pooled);                                     // [B, P]
  out.text_embeds = l2_normalize(text_b);                                              // [B, K, P]
  out.logits_per_video =
      at::einsum("bd,bkd->bk", {out.video_embeds, logit_scale.exp() * out.text_embeds});  // [B, K]
  out.logits_per_text = out.logits_per_video.t();                                      // [K, B]
  return out;
}

XCLIPModel load_xclip_model(const std::string& dir, const ModelOptions& o, const std::string& variant) {
  require_files(dir, {"config.json"}, "X-CLIP model");
  XCLIPModel model(load_xclip_config((std::filesystem::path(dir) / "config.json").string()), o);
  load_weights(*model, WeightIndex::open(find_weights_file(dir, "model", variant)), clip_weight_load_options());
  model->eval();
  return model;
}

}  // namespace aniclipart::models
