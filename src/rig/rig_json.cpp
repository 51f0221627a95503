// rig.json writer and reader (docs/rig-format.md).
#include "aniclipart/rig/rig_json.h"

#include <nlohmann/json.hpp>

#include "aniclipart/core/atomic_file.h"
#include "aniclipart/core/error.h"

namespace aniclipart::rig {

namespace {

using nlohmann::json;

json points_json(const std::vector<svg::Vec2>& pts) {
  json a = json::array();
  for (const auto& p : pts) a.push_back({p.x, p.y});
  return a;
}

std::vector<svg::Vec2> points_from(const json& a, const char* what, const std::string& file) {
  if (!a.is_array()) throw input_error(file, str_cat("\"", what, "\" must be an array of [x, y]"));
  std::vector<svg::Vec2> out;
  for (const auto& p : a) {
    if (!p.is_array() || p.size() != 2 || !p[0].is_number() || !p[1].is_number())
      throw input_error(file, str_cat("\"", what, "\" holds ", p.dump(), ", not [x, y]"));
    out.push_back({p[0].get<double>(), p[1].get<double>()});
  }
  return out;
}

template <size_t N>
std::vector<std::array<int, N>> ints_from(const json& a, const char* what, const std::string& file) {
  if (!a.is_array()) throw input_error(file, str_cat("\"", what, "\" must be an array"));
  std::vector<std::array<int, N>> out;
  for (const auto& r : a) {
    if (!r.is_array() || r.size() != N) throw input_error(file, str_cat("\"", what, "\" holds ", r.dump()));
    std::array<int, N> v{};
    for (size_t i = 0; i < N; ++i) {
      if (!r[i].is_number_integer()) throw input_error(file, str_cat("\"", what, "\" holds ", r.dump()));
      v[i] = r[i].get<int>();
    }
    out.push_back(v);
  }
  return out;
}

const json& need(const json& j, const char* key, const std::string& file) {
  if (!j.is_object() || !j.contains(key)) throw input_error(file, str_cat("missing \"", key, "\""));
  return j[key];
}

}  // namespace

std::string rig_to_json(const Rig& rig, const std::string& normalized_svg) {
  json j;
  j["format"] = "aniclipart-rig";
  j["version"] = 1;
  j["canvas"] = {rig.width, rig.height};
  j["automatic"] = rig.automatic;
  j["subdivided"] = rig.subdivided;
  j["min_angle"] = rig.min_angle;
  j["max_area"] = rig.max_area;
  j["keypoints"] = points_json(rig.keypoints);
  json bones = json::array();
  for (const auto& b : rig.bones) bones.push_back({b[0], b[1]});
  j["bones"] = bones;
  json layers = json::array();
  for (const auto& l : rig.layers) {
    json o;
    o["name"] = l.name;
    o["paths"] = l.paths;
    o["keypoint_indices"] = l.keypoint_indices;
    o["keypoint_vertices"] = l.keypoint_vertices;
    json tris = json::array();
    for (const auto& t : l.mesh.triangles) tris.push_back({t[0], t[1], t[2]});
    o["mesh"] = {{"vertices", points_json(l.mesh.vertices)}, {"triangles", tris}};
    layers.push_back(o);
  }
  j["layers"] = layers;
  json contours = json::array();
  for (size_t i = 0; i < rig.contours.size(); ++i)
    contours.push_back({{"path", rig.contour_path[i]},
                        {"closed", rig.contours[i].closed},
                        {"points", points_json(rig.contours[i].points)}});
  j["contours"] = contours;
  json counts = json::array();
  for (const auto& c : rig.contours) counts.push_back(c.points.size());
  j["contour_point_counts"] = counts;
  json binds = json::array();
  for (const auto& b : rig.bindings) binds.push_back({b.layer, b.triangle, b.weights[0], b.weights[1], b.weights[2]});
  j["bindings"] = binds;
  j["warnings"] = rig.warnings;
  if (!normalized_svg.empty()) j["scene_svg"] = normalized_svg;
  return j.dump() + "\n";
}

Rig rig_from_json(const std::string& text, const std::string& file) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    throw input_error(file, str_cat("not valid JSON: ", e.what()));
  }
  Rig r;
  try {
    const json& canvas = need(j, "canvas", file);
    if (!canvas.is_array() || canvas.size() != 2) throw input_error(file, "\"canvas\" must be [W, H]");
    r.width = canvas[0].get<double>();
    r.height = canvas[1].get<double>();
    r.keypoints = points_from(need(j, "keypoints", file), "keypoints", file);
    r.bones = ints_from<2>(need(j, "bones", file), "bones", file);
    r.max_area = need(j, "max_area", file).get<double>();
    r.min_angle = j.value("min_angle", 20.0);
    r.automatic = j.value("automatic", false);
    r.subdivided = j.value("subdivided", false);
    for (const auto& l : need(j, "layers", file)) {
      RigLayer layer;
      layer.name = l.value("name", std::string());
      layer.paths = need(l, "paths", file).get<std::vector<int>>();
      layer.keypoint_indices = need(l, "keypoint_indices", file).get<std::vector<int>>();
      layer.keypoint_vertices = need(l, "keypoint_vertices", file).get<std::vector<int>>();
      const json& m = need(l, "mesh", file);
      layer.mesh.vertices = points_from(need(m, "vertices", file), "vertices", file);
      layer.mesh.triangles = ints_from<3>(need(m, "triangles", file), "triangles", file);
      r.layers.push_back(std::move(layer));
    }
    if (j.contains("contours"))
      for (const auto& c : j["contours"]) {
        svg::Contour sc;
        sc.closed = c.value("closed", false);
        sc.points = points_from(need(c, "points", file), "points", file);
        r.contours.push_back(std::move(sc));
        r.contour_path.push_back(c.value("path", 0));
      }
    for (const auto& b : need(j, "bindings", file)) {
      if (!b.is_array() || b.size() != 5) throw input_error(file, str_cat("binding ", b.dump(), " is not [layer, triangle, b0, b1, b2]"));
      PointBinding pb;
      pb.layer = b[0].get<int>();
      pb.triangle = b[1].get<int>();
      pb.weights = {b[2].get<double>(), b[3].get<double>(), b[4].get<double>()};
      r.bindings.push_back(pb);
    }
    if (j.contains("warnings")) r.warnings = j["warnings"].get<std::vector<std::string>>();
  } catch (const json::exception& e) {
    throw input_error(file, str_cat("malformed rig: ", e.what()));
  }
  for (const auto& b : r.bindings)
    if (b.layer < 0 || b.layer >= static_cast<int>(r.layers.size()) || b.triangle < 0 ||
        b.triangle >= static_cast<int>(r.layers[b.layer].mesh.triangles.size()))
      throw input_error(file, "a binding refers to a missing layer or triangle");
  return r;
}

void write_rig_json(const std::string& path, const Rig& rig, const std::string& normalized_svg) {
  core::write_file_atomic(path, rig_to_json(rig, normalized_svg));
}

}  // namespace aniclipart::rig
