// rigged: rig.json + its normalized scene → the bound scene (rig contours in scene order).
#include "aniclipart/anim/rigged.h"

#include <nlohmann/json.hpp>

#include <vector>

#include "aniclipart/core/error.h"
#include "aniclipart/rig/rig_json.h"
#include "aniclipart/svg/read_svg.h"

namespace aniclipart::anim {

LayerHandles layer_handles(const rig::Rig& r, size_t l, const std::string& file) {
  const rig::RigLayer& layer = r.layers.at(l);
  if (layer.keypoint_indices.size() != layer.keypoint_vertices.size())
    throw input_error(file, str_cat("layer ", l, ": keypoint_indices and keypoint_vertices differ in length"));
  LayerHandles h;
  for (size_t i = 0; i < layer.keypoint_indices.size(); ++i) {
    const int k = layer.keypoint_indices[i], v = layer.keypoint_vertices[i];
    if (k < 0 || k >= static_cast<int>(r.keypoints.size()))
      throw input_error(file, str_cat("layer ", l, ": keypoint index ", k, " out of range"));
    if (v < 0 || v >= static_cast<int>(layer.mesh.vertices.size()))
      throw input_error(file, str_cat("layer ", l, ": keypoint vertex ", v, " out of range"));
    h.keypoints.push_back(k), h.vertices.push_back(v);
  }
  return h;
}

void check_bindings(const rig::Rig& r, const std::string& file) {
  for (const auto& b : r.bindings)
    if (b.layer < 0 || b.layer >= static_cast<int>(r.layers.size()) || b.triangle < 0 ||
        b.triangle >= static_cast<int>(r.layers[b.layer].mesh.triangles.size()))
      throw input_error(file, str_cat("a binding refers to layer ", b.layer, " triangle ", b.triangle,
                                      ", which the rig does not have"));
}

RiggedClipart make_rigged(const rig::Rig& rig, const std::string& scene_svg, const std::string& file) {
  RiggedClipart out;
  out.rig = rig;
  out.scene_svg = scene_svg;
  if (rig::is_bitmap_rig(rig)) {  // a texture carried by the mesh: no paths, no bindings
    out.scene.width = rig.width, out.scene.height = rig.height;
    out.rig_json = rig::rig_to_json(rig, "");
    return out;
  }
  if (scene_svg.empty()) throw input_error(file, "the rig has no \"scene_svg\" (the normalized scene with its paints)");
  out.scene = svg::read_svg_string(scene_svg, file + " (scene_svg)");
  if (rig.contour_path.size() != rig.contours.size())
    throw input_error(file, str_cat(rig.contours.size(), " contours but ", rig.contour_path.size(), " contour paths"));
  for (auto& p : out.scene.paths) p.contours.clear();
  std::vector<int64_t> start(rig.contours.size() + 1, 0);
  for (size_t c = 0; c < rig.contours.size(); ++c) {
    const int p = rig.contour_path[c];
    if (p < 0 || p >= static_cast<int>(out.scene.paths.size()))
      throw input_error(file, str_cat("contour ", c, " refers to path ", p, " of ", out.scene.paths.size()));
    out.scene.paths[p].contours.push_back(rig.contours[c]);
    start[c + 1] = start[c] + static_cast<int64_t>(rig.contours[c].points.size());
  }
  if (static_cast<int64_t>(rig.bindings.size()) != start.back())
    throw input_error(file, str_cat(rig.bindings.size(), " bindings for ", start.back(), " contour points"));
  // Contours are bound in rig order; the scene lists them path by path (a stable regrouping).
  std::vector<int64_t>& order = out.scene_order;
  order.reserve(start.back());
  for (size_t p = 0; p < out.scene.paths.size(); ++p)
    for (size_t c = 0; c < rig.contours.size(); ++c)
      if (rig.contour_path[c] == static_cast<int>(p))
        for (int64_t i = start[c]; i < start[c + 1]; ++i) order.push_back(i);
  out.rig_json = rig::rig_to_json(rig, scene_svg);
  return out;
}

RiggedClipart rigged_from_json(const std::string& rig_json, const std::string& file) {
  const rig::Rig r = rig::rig_from_json(rig_json, file);
  std::string scene_svg;
  try {
    const nlohmann::json j = nlohmann::json::parse(rig_json);
    if (j.contains("scene_svg") && j["scene_svg"].is_string()) scene_svg = j["scene_svg"].get<std::string>();
  } catch (const nlohmann::json::exception& e) {
    throw input_error(file, str_cat("not valid JSON: ", e.what()));
  }
  RiggedClipart out = make_rigged(r, scene_svg, file);
  out.rig_json = rig_json;
  return out;
}

}  // namespace aniclipart::anim
