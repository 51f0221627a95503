// Layer specifications: AniClipart's layer JSON and top-level SVG groups.
#include "aniclipart/rig/layers.h"

#include <algorithm>
#include <nlohmann/json.hpp>

#include "aniclipart/core/atomic_file.h"
#include "aniclipart/core/error.h"

namespace aniclipart::rig {

namespace {

std::vector<int> one_based(const nlohmann::json& arr, const char* key, size_t layer, const std::string& file) {
  if (!arr.is_array()) throw input_error(file, str_cat("layer ", layer, ": \"", key, "\" must be an array of integers"));
  std::vector<int> out;
  for (const auto& v : arr) {
    if (!v.is_number_integer() || v.get<long long>() < 1 || v.get<long long>() > 1000000000)
      throw input_error(file, str_cat("layer ", layer, ": \"", key, "\" holds ", v.dump(),
                                      "; indices are 1-based integers"));
    out.push_back(static_cast<int>(v.get<long long>() - 1));
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

}  // namespace

std::vector<LayerSpec> read_layer_json_string(const std::string& text, int path_count, int keypoint_count,
                                              const std::string& file) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw input_error(file, str_cat("not valid JSON: ", e.what()));
  }
  if (!j.is_array() || j.empty()) throw input_error(file, "a layer file is a non-empty JSON array of layers");
  std::vector<LayerSpec> layers;
  for (size_t i = 0; i < j.size(); ++i) {
    const auto& l = j[i];
    if (!l.is_object() || !l.contains("path_index"))
      throw input_error(file, str_cat("layer ", i, ": expected an object with \"path_index\" and \"control_index\""));
    LayerSpec s;
    s.name = l.contains("layer") && l["layer"].is_string() ? l["layer"].get<std::string>() : str_cat("layer", i);
    s.paths = one_based(l["path_index"], "path_index", i, file);
    if (l.contains("control_index")) s.keypoint_indices = one_based(l["control_index"], "control_index", i, file);
    layers.push_back(std::move(s));
  }
  check_layers(layers, path_count, keypoint_count, file);
  return layers;
}

std::vector<LayerSpec> read_layer_json_file(const std::string& path, int path_count, int keypoint_count) {
  return read_layer_json_string(core::read_file(path), path_count, keypoint_count, path);
}

std::string layer_json_string(const std::vector<LayerSpec>& layers) {
  nlohmann::json j = nlohmann::json::array();
  for (const auto& l : layers) {
    nlohmann::json o;
    o["layer"] = l.name;
    std::vector<int> p, k;
    for (int i : l.paths) p.push_back(i + 1);
    for (int i : l.keypoint_indices) k.push_back(i + 1);
    o["path_index"] = p;
    o["control_index"] = k;
    j.push_back(o);
  }
  return j.dump(2) + "\n";
}

std::vector<LayerSpec> layers_from_groups(const svg::Scene& scene) {
  std::vector<LayerSpec> layers;
  bool prev_grouped = false;
  std::string prev;
  for (size_t i = 0; i < scene.paths.size(); ++i) {
    const auto& g = scene.paths[i].groups;
    const bool grouped = !g.empty();
    const std::string key = grouped ? g.front() : std::string();
    const bool same = !layers.empty() && grouped && prev_grouped && key == prev;
    if (!same) {
      LayerSpec s;
      s.name = grouped && !key.empty() ? key : str_cat("layer", layers.size());
      layers.push_back(s);
    }
    layers.back().paths.push_back(static_cast<int>(i));
    prev_grouped = grouped;
    prev = key;
  }
  return layers;
}

void check_layers(const std::vector<LayerSpec>& layers, int path_count, int keypoint_count, const std::string& file) {
  if (layers.empty()) throw input_error(file, "no layers");
  std::vector<int> owner(path_count > 0 ? path_count : 0, -1);
  for (size_t i = 0; i < layers.size(); ++i) {
    if (layers[i].paths.empty()) throw input_error(file, str_cat("layer ", i, " (", layers[i].name, ") has no paths"));
    for (int p : layers[i].paths) {
      if (p < 0 || (path_count >= 0 && p >= path_count))
        throw input_error(file, str_cat("layer ", i, " (", layers[i].name, "): path ", p + 1,
                                        " (1-based) does not exist; the clipart has ", path_count, " paths"));
      if (path_count >= 0) {
        if (owner[p] >= 0)
          throw input_error(file, str_cat("path ", p + 1, " (1-based) is in layers ", owner[p], " and ", i));
        owner[p] = static_cast<int>(i);
      }
    }
    for (int k : layers[i].keypoint_indices)
      if (k < 0 || (keypoint_count >= 0 && k >= keypoint_count))
        throw input_error(file, str_cat("layer ", i, " (", layers[i].name, "): keypoint ", k + 1,
                                        " (1-based) does not exist; there are ", keypoint_count, " keypoints"));
  }
  for (int p = 0; p < static_cast<int>(owner.size()); ++p)
    if (owner[p] < 0) throw input_error(file, str_cat("path ", p + 1, " (1-based) is in no layer"));
}

}  // namespace aniclipart::rig
