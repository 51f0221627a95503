// config.json parsing for CLIP text, CLIP and X-CLIP models.
#include "aniclipart/models/clip/clip_config.h"

#include <nlohmann/json.hpp>

#include "aniclipart/core/atomic_file.h"
#include "aniclipart/core/error.h"
#include "aniclipart/models/nn/layers.h"

namespace aniclipart::models {
namespace {

using nlohmann::json;

json parse(const std::string& text, const std::string& where) {
  try {
    json j = json::parse(text);
    if (!j.is_object()) throw input_error(where, "config must be a JSON object");
    return j;
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    throw input_error(where, str_cat("not valid JSON: ", e.what()));
  }
}

template <typename T>
void get(const json& j, const char* key, T& dst, const std::string& where) {
  if (!j.contains(key) || j[key].is_null()) return;
  try {
    dst = j[key].get<T>();
  } catch (const std::exception&) {
    throw input_error(where, str_cat("config field \"", key, "\" has the wrong type"));
  }
}

void check_positive(int64_t v, const char* name, const std::string& where) {
  if (v <= 0) throw input_error(where, str_cat("config field \"", name, "\" must be positive, got ", v));
}

void check_heads(int64_t hidden, int64_t heads, const char* what, const std::string& where) {
  check_positive(hidden, what, where);
  check_positive(heads, what, where);
  if (hidden % heads != 0)
    throw input_error(where, str_cat(what, ": hidden size ", hidden, " is not divisible by ", heads, " attention heads"));
}

// A sub-config: "text_config" (or the legacy "text_config_dict"), else empty (all defaults).
const json& sub(const json& j, const char* name, const char* legacy) {
  static const json empty = json::object();
  if (j.contains(name) && j[name].is_object()) return j[name];
  if (j.contains(legacy) && j[legacy].is_object()) return j[legacy];
  return empty;
}

CLIPTextConfig text_from(const json& j, const std::string& where) {
  CLIPTextConfig c;
  get(j, "vocab_size", c.vocab_size, where);
  get(j, "hidden_size", c.hidden_size, where);
  get(j, "intermediate_size", c.intermediate_size, where);
  get(j, "num_hidden_layers", c.num_hidden_layers, where);
  get(j, "num_attention_heads", c.num_attention_heads, where);
  get(j, "max_position_embeddings", c.max_position_embeddings, where);
  get(j, "hidden_act", c.hidden_act, where);
  get(j, "layer_norm_eps", c.layer_norm_eps, where);
  get(j, "eos_token_id", c.eos_token_id, where);
  check_positive(c.vocab_size, "vocab_size", where);
  check_positive(c.intermediate_size, "intermediate_size", where);
  check_positive(c.max_position_embeddings, "max_position_embeddings", where);
  if (c.num_hidden_layers < 0) throw input_error(where, "config field \"num_hidden_layers\" is negative");
  check_heads(c.hidden_size, c.num_attention_heads, "text model", where);
  parse_activation(c.hidden_act, where);
  return c;
}

CLIPVisionConfig vision_from(const json& j, const std::string& where) {
  CLIPVisionConfig c;
  get(j, "hidden_size", c.hidden_size, where);
  get(j, "intermediate_size", c.intermediate_size, where);
  get(j, "num_hidden_layers", c.num_hidden_layers, where);
  get(j, "num_attention_heads", c.num_attention_heads, where);
  get(j, "num_channels", c.num_channels, where);
  get(j, "image_size", c.image_size, where);
  get(j, "patch_size", c.patch_size, where);
  get(j, "hidden_act", c.hidden_act, where);
  get(j, "layer_norm_eps", c.layer_norm_eps, where);
  get(j, "num_frames", c.num_frames, where);
  get(j, "mit_hidden_size", c.mit_hidden_size, where);
  get(j, "mit_intermediate_size", c.mit_intermediate_size, where);
  get(j, "mit_num_hidden_layers", c.mit_num_hidden_layers, where);
  get(j, "mit_num_attention_heads", c.mit_num_attention_heads, where);
  check_heads(c.hidden_size, c.num_attention_heads, "vision model", where);
  check_positive(c.intermediate_size, "intermediate_size", where);
  check_positive(c.num_channels, "num_channels", where);
  check_positive(c.patch_size, "patch_size", where);
  check_positive(c.num_frames, "num_frames", where);
  if (c.image_size < c.patch_size) throw input_error(where, "vision config: image_size is smaller than patch_size");
  parse_activation(c.hidden_act, where);
  return c;
}

}  // namespace

CLIPTextConfig parse_clip_text_config(const std::string& text, const std::string& where) {
  const json j = parse(text, where);
  const json& t = sub(j, "text_config", "text_config_dict");
  return text_from(t.empty() ? j : t, where);
}

CLIPTextConfig load_clip_text_config(const std::string& path) {
  return parse_clip_text_config(core::read_file(path), path);
}

CLIPConfig load_clip_config(const std::string& path) {
  const json j = parse(core::read_file(path), path);
  CLIPConfig c;
  c.text = text_from(sub(j, "text_config", "text_config_dict"), path);
  c.vision = vision_from(sub(j, "vision_config", "vision_config_dict"), path);
  get(j, "projection_dim", c.projection_dim, path);
  get(j, "logit_scale_init_value", c.logit_scale_init_value, path);
  check_positive(c.projection_dim, "projection_dim", path);
  return c;
}

XCLIPConfig load_xclip_config(const std::string& path) {
  const json j = parse(core::read_file(path), path);
  XCLIPConfig c;
  c.text = text_from(sub(j, "text_config", "text_config_dict"), path);
  c.vision = vision_from(sub(j, "vision_config", "vision_config_dict"), path);
  get(j, "projection_dim", c.projection_dim, path);
  get(j, "prompt_layers", c.prompt_layers, path);
  get(j, "prompt_alpha", c.prompt_alpha, path);
  get(j, "prompt_hidden_act", c.prompt_hidden_act, path);
  get(j, "prompt_num_attention_heads", c.prompt_num_attention_heads, path);
  get(j, "logit_scale_init_value", c.logit_scale_init_value, path);
  check_heads(c.projection_dim, c.prompt_num_attention_heads, "prompt generator", path);
  check_heads(c.vision.mit_hidden_size, c.vision.mit_num_attention_heads, "MIT", path);
  if (c.vision.mit_hidden_size != c.projection_dim)
    throw input_error(path, str_cat("X-CLIP needs mit_hidden_size (", c.vision.mit_hidden_size, ") == projection_dim (",
                                    c.projection_dim, ")"));
  parse_activation(c.prompt_hidden_act, path);
  return c;
}

}  // namespace aniclipart::models
