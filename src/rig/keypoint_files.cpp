// AniClipart keypoint/skeleton files and COCO-17 pose JSON.
#include "aniclipart/rig/keypoint_files.h"


#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <pugixml.hpp>
#include <set>
#include <sstream>

#include "aniclipart/core/atomic_file.h"
#include "aniclipart/core/error.h"
#include "aniclipart/rig/human_template.h"

namespace aniclipart::rig {

namespace {

bool parse_number(const char* s, double& out) {
  if (!s) return false;
  char* end = nullptr;
  out = std::strtod(s, &end);
  if (end == s) return false;
  while (*end == ' ') ++end;
  if (*end == 'p' && end[1] == 'x') end += 2;
  while (*end == ' ') ++end;
  return *end == 0 && std::isfinite(out);
}

std::string fmt(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

}  // namespace

KeypointFile read_keypoint_svg_string(const std::string& text, const std::string& file) {
  pugi::xml_document doc;
  const pugi::xml_parse_result r = doc.load_buffer(text.data(), text.size());
  if (!r) throw input_error(file, str_cat("not valid XML: ", r.description(), " at byte ", r.offset));
  pugi::xml_node svg = doc.child("svg");
  if (!svg) throw input_error(file, "no <svg> root element");
  KeypointFile kf;
  if (const char* vb = svg.attribute("viewBox").value(); vb && *vb) {
    std::string v(vb);
    for (char& c : v)
      if (c == ',') c = ' ';
    std::istringstream is(v);
    if (!(is >> kf.view_x >> kf.view_y >> kf.view_width >> kf.view_height))
      throw input_error(file, str_cat("bad viewBox \"", vb, "\""));
  } else {
    parse_number(svg.attribute("width").value(), kf.view_width);
    parse_number(svg.attribute("height").value(), kf.view_height);
  }
  size_t index = 0;
  // Document order walk (comments are not elements, so commented-out circles are skipped).
  struct Walker : pugi::xml_tree_walker {
    std::vector<pugi::xml_node> circles;
    bool for_each(pugi::xml_node& node) override {
      if (node.type() == pugi::node_element && std::string(node.name()) == "circle") circles.push_back(node);
      return true;
    }
  } walker;
  svg.traverse(walker);
  for (const auto& c : walker.circles) {
    for (pugi::xml_node a = c; a && a != doc; a = a.parent())
      if (a.attribute("transform"))
        throw input_error(file, str_cat("circle ", index, " is under a transform; flatten the keypoint file first"));
    double x = 0, y = 0;
    const char* cx = c.attribute("cx").value();
    const char* cy = c.attribute("cy").value();
    if ((*cx && !parse_number(cx, x)) || (*cy && !parse_number(cy, y)))
      throw input_error(file, str_cat("circle ", index, ": cx/cy \"", cx, "\", \"", cy, "\" are not numbers"));
    kf.points.push_back({x, y});
    ++index;
  }
  if (kf.points.empty()) throw input_error(file, "no <circle> keypoints found");
  return kf;
}

std::vector<svg::Vec2> frame_to_canvas(const std::vector<svg::Vec2>& points, double x0, double y0, double w, double h,
                                       double n) {
  ANICLIPART_CHECK(w > 0 && h > 0 && n > 0, "frame and canvas sizes must be positive");
  const double s = n / std::max(w, h);
  std::vector<svg::Vec2> out;
  out.reserve(points.size());
  for (const auto& p : points) out.push_back({s * (p.x - x0 - w / 2) + n / 2, s * (p.y - y0 - h / 2) + n / 2});
  return out;
}

KeypointFile read_keypoint_svg_file(const std::string& path) { return read_keypoint_svg_string(core::read_file(path), path); }

std::vector<std::array<int, 2>> read_skeleton_string(const std::string& text, int keypoint_count, const std::string& file) {
  std::vector<std::array<int, 2>> bones;
  std::set<std::pair<int, int>> seen;
  std::istringstream in(text);
  std::string line;
  for (int ln = 1; std::getline(in, line); ++ln) {
    const size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream ls(line);
    long long i = 0, j = 0;
    std::string rest;
    if (!(ls >> i >> j) || (ls >> rest))
      throw input_error(file, str_cat("line ", ln, ": expected two keypoint indices \"i j\", got \"", line, "\""));
    if (i == j) throw input_error(file, str_cat("line ", ln, ": bone joins keypoint ", i, " to itself"));
    if (i < 0 || j < 0 || (keypoint_count >= 0 && (i >= keypoint_count || j >= keypoint_count)))
      throw input_error(file, str_cat("line ", ln, ": bone (", i, ", ", j, ") is out of range; keypoints are 0..",
                                      keypoint_count - 1));
    const std::pair<int, int> key{static_cast<int>(std::min(i, j)), static_cast<int>(std::max(i, j))};
    if (!seen.insert(key).second) continue;
    bones.push_back({static_cast<int>(i), static_cast<int>(j)});
  }
  return bones;
}

std::vector<std::array<int, 2>> read_skeleton_file(const std::string& path, int keypoint_count) {
  return read_skeleton_string(core::read_file(path), keypoint_count, path);
}

std::string keypoint_svg_string(const std::vector<svg::Vec2>& points, double width, double height) {
  std::ostringstream os;
  os << "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 " << fmt(width) << " " << fmt(height) << "\" width=\""
     << fmt(width) << "\" height=\"" << fmt(height) << "\">\n";
  for (const auto& p : points)
    os << "  <circle fill=\"black\" cx=\"" << fmt(p.x) << "\" cy=\"" << fmt(p.y) << "\" r=\"4.4\"/>\n";
  os << "</svg>\n";
  return os.str();
}

std::string skeleton_string(const std::vector<std::array<int, 2>>& bones) {
  std::ostringstream os;
  for (const auto& b : bones) os << b[0] << " " << b[1] << "\n";
  return os.str();
}

Pose13 merge_coco17(const std::vector<svg::Vec2>& c) {
  ANICLIPART_CHECK(c.size() == 17, "a COCO pose has 17 points, got ", c.size());
  Pose13 p;
  svg::Vec2 face{0, 0};
  for (int i = 0; i < 5; ++i) face = face + 0.2 * c[i];
  p.points.push_back(face);
  for (int i = 5; i < 17; ++i) p.points.push_back(c[i]);
  // COCO bones without the face ones, re-indexed (−4), plus face to both shoulders (§6.2).
  p.bones = human_bones();
  return p;
}

namespace {

bool read_points(const nlohmann::json& v, std::vector<svg::Vec2>& out) {
  out.clear();
  if (!v.is_array()) return false;
  if (v.size() == 17 && v[0].is_array()) {
    for (const auto& p : v) {
      if (!p.is_array() || p.size() < 2 || !p[0].is_number() || !p[1].is_number()) return false;
      out.push_back({p[0].get<double>(), p[1].get<double>()});
    }
    return true;
  }
  if ((v.size() == 51 || v.size() == 34) && v[0].is_number()) {
    const size_t stride = v.size() / 17;
    for (size_t i = 0; i < 17; ++i) {
      if (!v[i * stride].is_number() || !v[i * stride + 1].is_number()) return false;
      out.push_back({v[i * stride].get<double>(), v[i * stride + 1].get<double>()});
    }
    return true;
  }
  return false;
}

double score_of(const nlohmann::json& o) {
  for (const char* k : {"score", "bbox_score"})
    if (o.contains(k) && o[k].is_number()) return o[k].get<double>();
  return 0;
}

// Finds the 17 points in the supported layouts; the best-scoring person when there are several.
bool find_pose(const nlohmann::json& j, std::vector<svg::Vec2>& out, int depth = 0) {
  if (depth > 4) return false;
  if (read_points(j, out)) return true;
  if (j.is_object()) {
    if (j.contains("keypoints") && read_points(j["keypoints"], out)) return true;
    for (const char* k : {"instance_info", "predictions", "annotations", "people", "instances"})
      if (j.contains(k) && find_pose(j[k], out, depth + 1)) return true;
    return false;
  }
  if (j.is_array()) {
    double best = -1e300;
    bool found = false;
    std::vector<svg::Vec2> cand;
    for (const auto& e : j) {
      if (!find_pose(e, cand, depth + 1)) continue;
      const double s = e.is_object() ? score_of(e) : 0;
      if (!found || s > best) best = s, out = cand, found = true;
    }
    return found;
  }
  return false;
}

}  // namespace

Pose13 read_coco_pose_string(const std::string& text, const std::string& file) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw input_error(file, str_cat("not valid JSON: ", e.what()));
  }
  std::vector<svg::Vec2> pts;
  if (!find_pose(j, pts))
    throw input_error(file, "no 17-point COCO pose found (expected \"keypoints\": 17 [x, y] pairs or 51 numbers)");
  for (size_t i = 0; i < pts.size(); ++i)
    if (!std::isfinite(pts[i].x) || !std::isfinite(pts[i].y))
      throw input_error(file, str_cat("pose point ", i, " is not finite"));
  return merge_coco17(pts);
}

Pose13 read_coco_pose_file(const std::string& path) { return read_coco_pose_string(core::read_file(path), path); }

}  // namespace aniclipart::rig
