// CLIPModel: vision tower, projections, similarity.
#include "aniclipart/models/clip/clip_model.h"

#include <ATen/ATen.h>

#include <filesystem>

#include "aniclipart/core/error.h"
#include "aniclipart/models/io/model_resolve.h"

namespace aniclipart::models {

CLIPVisionEmbeddingsImpl::CLIPVisionEmbeddingsImpl(const CLIPVisionConfig& c, const at::TensorOptions& opts)
    : image_size(c.image_size) {
  const int64_t grid = c.image_size / c.patch_size;
  class_embedding = register_parameter("class_embedding", at::empty({c.hidden_size}, opts));
  patch_embedding = register_module("patch_embedding",
                                    Conv2d(c.num_channels, c.hidden_size, c.patch_size, c.patch_size, 0, false, opts));
  position_embedding = register_module("position_embedding", Embedding(grid * grid + 1, c.hidden_size, opts));
}

at::Tensor CLIPVisionEmbeddingsImpl::forward(const at::Tensor& pixel_values) {
  ANICLIPART_CHECK(pixel_values.dim() == 4 && pixel_values.size(1) == patch_embedding->weight.size(1) &&
                       pixel_values.size(2) == image_size && pixel_values.size(3) == image_size,
                   "pixel_values must have shape [N, ", patch_embedding->weight.size(1), ", ", image_size, ", ", image_size,
                   "], got ", pixel_values.sizes());
  const at::Tensor x = pixel_values.to(class_embedding.options());                   // [N, C, S, S]
  const int64_t N = x.size(0), D = class_embedding.size(0);
  const at::Tensor patches = patch_embedding->forward(x).flatten(2).transpose(1, 2);  // [N, g², D]
  const at::Tensor cls = class_embedding.view({1, 1, D}).expand({N, 1, D});          // [N, 1, D]
  return at::cat({cls, patches}, 1) + position_embedding->weight.unsqueeze(0);       // [N, 1 + g², D]
}

CLIPVisionTransformerImpl::CLIPVisionTransformerImpl(const CLIPVisionConfig& c, const at::TensorOptions& opts) {
  CLIPLayerDims d{c.hidden_size, c.intermediate_size, c.num_attention_heads, c.layer_norm_eps,
                  parse_activation(c.hidden_act, "vision config")};
  embeddings = register_module("embeddings", CLIPVisionEmbeddings(c, opts));
  pre_layrnorm = register_module("pre_layrnorm", LayerNorm(c.hidden_size, c.layer_norm_eps, opts));
  encoder = register_module("encoder", CLIPEncoder(d, c.num_hidden_layers, opts));
  post_layernorm = register_module("post_layernorm", LayerNorm(c.hidden_size, c.layer_norm_eps, opts));
}

CLIPVisionOutput CLIPVisionTransformerImpl::forward(const at::Tensor& pixel_values) {
  at::Tensor h = pre_layrnorm->forward(embeddings->forward(pixel_values));  // [N, 1 + g², D]
  h = encoder->forward(h);                                                   // [N, 1 + g², D]
  return {h, post_layernorm->forward(h.select(1, 0))};                       // [N, 1 + g², D], [N, D]
}

CLIPModelImpl::CLIPModelImpl(const CLIPConfig& c, const ModelOptions& o) : config(c), options(o) {
  const at::TensorOptions opts = o.tensor_options();
  text_model = register_module("text_model", CLIPTextTransformer(c.text, opts));
  vision_model = register_module("vision_model", CLIPVisionTransformer(c.vision, opts));
  visual_projection = register_module("visual_projection", Linear(c.vision.hidden_size, c.projection_dim, false, opts));
  text_projection = register_module("text_projection", Linear(c.text.hidden_size, c.projection_dim, false, opts));
  logit_scale = register_parameter("logit_scale", at::empty({}, opts));
}

at::Tensor CLIPModelImpl::get_image_features(const at::Tensor& pixel_values) {
  return visual_projection->forward(vision_model->forward(pixel_values).pooler_output);  // [N, P]
}

at::Tensor CLIPModelImpl::get_text_features(const at::Tensor& input_ids, const at::Tensor& attention_mask) {
  return text_projection->forward(text_model->forward(input_ids, attention_mask).pooler_output);  // [T, P]
}

at::Tensor l2_normalize(const at::Tensor& x) { return x / x.norm(2, -1, true); }

CLIPOutput CLIPModelImpl::forward(const at::Tensor& pixel_values, const at::Tensor& input_ids,
                                  const at::Tensor& attention_mask) {
  CLIPOutput out;
  const CLIPVisionOutput v = vision_model->forward(pixel_values);                          // [N, 1+g², Dv], [N, Dv]
  const CLIPTextOutput t = text_model->forward(input_ids, attention_mask);                 // [T, L, Dt], [T, Dt]
  out.vision_last_hidden_state = v.last_hidden_state;
  out.text_last_hidden_state = t.last_hidden_state;
  out.image_features = visual_projection->forward(v.pooler_output);                        // [N, P]
  out.text_features = text_projection->forward(t.pooler_output);                           // [T, P]
  out.image_embeds = l2_normalize(out.image_features);                                     // [N, P]
  out.text_embeds = l2_normalize(out.text_features);                                       // [T, P]
  out.logits_per_text = at::matmul(out.text_embeds, out.image_embeds.t()) * logit_scale.exp();  // [T, N]
  out.logits_per_image = out.logits_per_text.t();                                          // [N, T]
  return out;
}

CLIPModel load_clip_model(const std::string& dir, const ModelOptions& o, const std::string& variant) {
  require_files(dir, {"config.json"}, "CLIP model");
  CLIPModel model(load_clip_config((std::filesystem::path(dir) / "config.json").string()), o);
  load_weights(*model, WeightIndex::open(find_weights_file(dir, "model", variant)), clip_weight_load_options());
  model->eval();
  return model;
}

}  // namespace aniclipart::models
