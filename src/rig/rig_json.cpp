// rig.json writer and reader (docs/rig-format.md).
#include "aniclipart/rig/rig_json.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdint>

#include "aniclipart/core/atomic_file.h"
#include "aniclipart/core/error.h"
#include "aniclipart/imageio/png.h"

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

// An integer that fits an int (a float, a huge integer or another type is refused, naming `what`).
int int_from(const json& v, const char* what, const std::string& file) {
  const bool fits = v.is_number_unsigned() ? v.get<uint64_t>() <= static_cast<uint64_t>(INT_MAX)
                    : v.is_number_integer() && v.get<int64_t>() >= INT_MIN && v.get<int64_t>() <= INT_MAX;
  if (!fits)
    throw input_error(file, str_cat("\"", what, "\" must hold integers, got ", v.dump()));
  return static_cast<int>(v.get<int64_t>());
}

std::vector<int> int_list(const json& a, const char* what, const std::string& file) {
  if (!a.is_array()) throw input_error(file, str_cat("\"", what, "\" must be an array of integers"));
  std::vector<int> out;
  for (const auto& v : a) out.push_back(int_from(v, what, file));
  return out;
}

template <size_t N>
std::vector<std::array<int, N>> ints_from(const json& a, const char* what, const std::string& file) {
  if (!a.is_array()) throw input_error(file, str_cat("\"", what, "\" must be an array"));
  std::vector<std::array<int, N>> out;
  for (const auto& r : a) {
    if (!r.is_array() || r.size() != N) throw input_error(file, str_cat("\"", what, "\" holds ", r.dump()));
    std::array<int, N> v{};
    for (size_t i = 0; i < N; ++i) v[i] = int_from(r[i], what, file);
    out.push_back(v);
  }
  return out;
}

const json& need(const json& j, const char* key, const std::string& file) {
  if (!j.is_object() || !j.contains(key)) throw input_error(file, str_cat("missing \"", key, "\""));
  return j[key];
}

constexpr char kBase64[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

std::string base64_encode(const std::string& bytes) {
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (size_t i = 0; i < bytes.size(); i += 3) {
    const size_t n = std::min<size_t>(3, bytes.size() - i);
    uint32_t v = 0;
    for (size_t k = 0; k < 3; ++k) v = (v << 8) | (k < n ? static_cast<uint8_t>(bytes[i + k]) : 0u);
    for (size_t k = 0; k < 4; ++k) out.push_back(k <= n ? kBase64[(v >> (18 - 6 * k)) & 63] : '=');
  }
  return out;
}

// Strict RFC 4648 base64 (no line breaks); throws input_error on anything else.
std::string base64_decode(const std::string& text, const std::string& file) {
  auto value = [](char c) -> int {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    return c == '+' ? 62 : c == '/' ? 63 : -1;
  };
  if (text.size() % 4 != 0) throw input_error(file, "\"source\".\"png_base64\" is not base64 (length not a multiple of 4)");
  std::string out;
  out.reserve(text.size() / 4 * 3);
  for (size_t i = 0; i < text.size(); i += 4) {
    uint32_t v = 0;
    int pad = 0;
    for (size_t k = 0; k < 4; ++k) {
      const char c = text[i + k];
      const bool last_group = i + 4 == text.size();
      if (c == '=' && last_group && k >= 2 && (k == 3 || text[i + 3] == '=')) {
        ++pad;
        v <<= 6;
        continue;
      }
      const int d = value(c);
      if (d < 0 || pad > 0) throw input_error(file, "\"source\".\"png_base64\" is not base64");
      v = (v << 6) | static_cast<uint32_t>(d);
    }
    for (int k = 0; k < 3 - pad; ++k) out.push_back(static_cast<char>((v >> (16 - 8 * k)) & 0xff));
  }
  return out;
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
  j["template"] = rig.rig_template;
  j["keypoints"] = points_json(rig.keypoints);
  if (!rig.keypoint_names.empty()) j["keypoint_names"] = rig.keypoint_names;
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
  j["notes"] = rig.notes;
  if (!normalized_svg.empty()) j["scene_svg"] = normalized_svg;
  if (is_bitmap_rig(rig)) {
    const BitmapSource& b = rig.bitmap;
    j["source"] = {{"kind", "png"},
                   {"width", b.image.width},
                   {"height", b.image.height},
                   {"texture_scale", b.texture_scale},
                   {"texture_offset", {b.texture_offset_x, b.texture_offset_y}},
                   {"png_base64", base64_encode(imageio::encode_png(b.image))}};
  }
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
    if (!(r.width > 0) || !(r.height > 0)) throw input_error(file, "\"canvas\" must be a positive [W, H]");
    r.keypoints = points_from(need(j, "keypoints", file), "keypoints", file);
    r.bones = ints_from<2>(need(j, "bones", file), "bones", file);
    r.max_area = need(j, "max_area", file).get<double>();
    r.min_angle = j.value("min_angle", 20.0);
    r.automatic = j.value("automatic", false);
    r.subdivided = j.value("subdivided", false);
    r.rig_template = j.value("template", std::string(r.automatic ? "none" : "given"));
    if (j.contains("keypoint_names")) {
      r.keypoint_names = j["keypoint_names"].get<std::vector<std::string>>();
      if (r.keypoint_names.size() != r.keypoints.size())
        throw input_error(file, str_cat("\"keypoint_names\" has ", r.keypoint_names.size(), " names for ",
                                        r.keypoints.size(), " keypoints"));
    }
    for (const auto& l : need(j, "layers", file)) {
      RigLayer layer;
      layer.name = l.value("name", std::string());
      layer.paths = int_list(need(l, "paths", file), "paths", file);
      layer.keypoint_indices = int_list(need(l, "keypoint_indices", file), "keypoint_indices", file);
      layer.keypoint_vertices = int_list(need(l, "keypoint_vertices", file), "keypoint_vertices", file);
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
        r.contour_path.push_back(c.contains("path") ? int_from(c["path"], "path", file) : 0);
      }
    for (const auto& b : need(j, "bindings", file)) {
      if (!b.is_array() || b.size() != 5) throw input_error(file, str_cat("binding ", b.dump(), " is not [layer, triangle, b0, b1, b2]"));
      PointBinding pb;
      pb.layer = int_from(b[0], "bindings", file);
      pb.triangle = int_from(b[1], "bindings", file);
      pb.weights = {b[2].get<double>(), b[3].get<double>(), b[4].get<double>()};
      r.bindings.push_back(pb);
    }
    if (j.contains("warnings")) r.warnings = j["warnings"].get<std::vector<std::string>>();
    if (j.contains("notes")) r.notes = j["notes"].get<std::vector<std::string>>();
    if (j.contains("source")) {
      const json& src = j["source"];
      const std::string kind = need(src, "kind", file).get<std::string>();
      if (kind == "png") {
        r.source_kind = SourceKind::Png;
        const json& off = need(src, "texture_offset", file);
        if (!off.is_array() || off.size() != 2) throw input_error(file, "\"source\".\"texture_offset\" must be [x, y]");
        r.bitmap.texture_scale = need(src, "texture_scale", file).get<double>();
        r.bitmap.texture_offset_x = off[0].get<double>();
        r.bitmap.texture_offset_y = off[1].get<double>();
        r.bitmap.image = imageio::decode_png(base64_decode(need(src, "png_base64", file).get<std::string>(), file),
                                             file + " (source.png_base64)");
        if (src.contains("width") && src.contains("height") &&
            (int_from(src["width"], "width", file) != r.bitmap.image.width ||
             int_from(src["height"], "height", file) != r.bitmap.image.height))
          throw input_error(file, "\"source\" width/height do not match its PNG");
        if (!(r.bitmap.texture_scale > 0) || !std::isfinite(r.bitmap.texture_scale) ||
            !std::isfinite(r.bitmap.texture_offset_x) || !std::isfinite(r.bitmap.texture_offset_y))
          throw input_error(file, "\"source\" texture_scale must be positive and texture_offset finite");
        if (r.layers.size() != 1) throw input_error(file, str_cat("a bitmap rig has one layer, this one has ", r.layers.size()));
      } else if (kind != "svg") {
        throw input_error(file, str_cat("\"source\".\"kind\" must be \"svg\" or \"png\", got \"", kind, "\""));
      }
    }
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
