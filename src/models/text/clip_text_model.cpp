// CLIPTextModel forward and loading.
#include "aniclipart/models/text/clip_text_model.h"

#include <ATen/ATen.h>

#include <filesystem>

#include "aniclipart/core/error.h"
#include "aniclipart/models/io/model_resolve.h"

namespace aniclipart::models {

CLIPTextEmbeddingsImpl::CLIPTextEmbeddingsImpl(const CLIPTextConfig& c, const at::TensorOptions& opts) {
  token_embedding = register_module("token_embedding", Embedding(c.vocab_size, c.hidden_size, opts));
  position_embedding = register_module("position_embedding", Embedding(c.max_position_embeddings, c.hidden_size, opts));
}

at::Tensor CLIPTextEmbeddingsImpl::forward(const at::Tensor& ids) {
  const int64_t L = ids.size(1);
  ANICLIPART_CHECK(L <= position_embedding->weight.size(0), "input_ids has ", L, " tokens but the model has only ",
                   position_embedding->weight.size(0), " positions");
  return token_embedding->forward(ids) + position_embedding->weight.slice(0, 0, L).unsqueeze(0);  // [B, L, D]
}

CLIPTextTransformerImpl::CLIPTextTransformerImpl(const CLIPTextConfig& c, const at::TensorOptions& opts) : config(c) {
  CLIPLayerDims d{c.hidden_size, c.intermediate_size, c.num_attention_heads, c.layer_norm_eps,
                  parse_activation(c.hidden_act, "text config")};
  embeddings = register_module("embeddings", CLIPTextEmbeddings(c, opts));
  encoder = register_module("encoder", CLIPEncoder(d, c.num_hidden_layers, opts));
  final_layer_norm = register_module("final_layer_norm", LayerNorm(c.hidden_size, c.layer_norm_eps, opts));
}

CLIPTextOutput CLIPTextTransformerImpl::forward(const at::Tensor& input_ids_in, const at::Tensor& attention_mask) {
  ANICLIPART_CHECK(input_ids_in.dim() == 2, "input_ids must have shape [B, L], got ", input_ids_in.sizes());
  ANICLIPART_CHECK(!attention_mask.defined() || attention_mask.sizes() == input_ids_in.sizes(),
                   "attention_mask must have the shape of input_ids ", input_ids_in.sizes(), ", got ",
                   attention_mask.sizes());
  const at::TensorOptions opts = final_layer_norm->weight.options();
  const at::Tensor ids = input_ids_in.to(opts.device(), at::kLong);                        // [B, L]
  ANICLIPART_CHECK(ids.numel() == 0 || (ids.min().item<int64_t>() >= 0 && ids.max().item<int64_t>() < config.vocab_size),
                   "input_ids must lie in [0, ", config.vocab_size, ")");
  const int64_t L = ids.size(1);
  at::Tensor h = embeddings->forward(ids);                                                 // [B, L, D]
  h = encoder->forward(h, causal_attention_bias(L, opts, attention_mask));                 // [B, L, D]
  h = final_layer_norm->forward(h);                                                        // [B, L, D]
  // Pooling as transformers 4.40: legacy eos id 2 → argmax(ids) (the eos has the largest id), otherwise the
  // first position holding eos_token_id.
  const at::Tensor pos = config.eos_token_id == 2 ? ids.argmax(-1) : ids.eq(config.eos_token_id).to(at::kInt).argmax(-1);  // [B]
  const int64_t B = ids.size(0), D = h.size(2);
  const at::Tensor pooled = h.gather(1, pos.view({B, 1, 1}).expand({B, 1, D})).squeeze(1);  // [B, D]
  return {h, pooled};
}

CLIPTextModelImpl::CLIPTextModelImpl(const CLIPTextConfig& c, const ModelOptions& o) : options(o) {
  text_model = register_module("text_model", CLIPTextTransformer(c, o.tensor_options()));
}

CLIPTextOutput CLIPTextModelImpl::forward(const at::Tensor& input_ids, const at::Tensor& attention_mask) {
  return text_model->forward(input_ids, attention_mask);
}

WeightLoadOptions clip_weight_load_options() {
  WeightLoadOptions o;
  o.ignore = {"*embeddings.position_ids"};
  return o;
}

CLIPTextModel load_clip_text_model(const std::string& dir, const ModelOptions& o, const std::string& variant) {
  require_files(dir, {"config.json"}, "text encoder");
  CLIPTextModel model(load_clip_text_config((std::filesystem::path(dir) / "config.json").string()), o);
  load_weights(*model, WeightIndex::open(find_weights_file(dir, "model", variant)), clip_weight_load_options());
  model->eval();
  return model;
}

}  // namespace aniclipart::models
