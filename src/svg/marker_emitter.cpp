// SceneBuilder: markers (marker-start, marker-mid, marker-end) on path, line, polyline and
// polygon, turned into ordinary paths at import: one instance of the marker's content per vertex,
// placed by refX/refY, oriented (orient: auto, auto-start-reverse, an angle), scaled by the stroke
// width (markerUnits) and the viewBox, clipped to the marker viewport unless overflow is visible.
// Context paints (context-fill, context-stroke) inside the marker take the shape's paints.
#include <cmath>

#include "aniclipart/svg/document_size.h"
#include "aniclipart/svg/geometry.h"
#include "aniclipart/svg/length.h"
#include "svg/number_lexer.h"
#include "svg/scene_builder.h"
#include "svg/xml_names.h"

namespace aniclipart::svg::detail {

namespace {

constexpr double kPi = 3.14159265358979323846;

struct Vertex {
  Vec2 p;
  bool has_in = false, has_out = false;
  Vec2 in, out;  ///< incoming and outgoing directions
};

Vec2 start_tangent(const Cubic& q) {
  for (int k = 1; k <= 3; ++k)
    if (q[k] != q[0]) return q[k] - q[0];
  return {0, 0};
}

Vec2 end_tangent(const Cubic& q) {
  for (int k = 2; k >= 0; --k)
    if (q[k] != q[3]) return q[3] - q[k];
  return {0, 0};
}

double angle_of(Vec2 v) { return std::atan2(v.y, v.x) * 180 / kPi; }

// The marker angle at a vertex: the bisector of the incoming and outgoing directions.
double vertex_angle(const Vertex& v) {
  if (v.has_in && v.has_out) {
    const double a = angle_of(v.in), b = angle_of(v.out);
    double d = b - a;
    while (d > 180) d -= 360;
    while (d <= -180) d += 360;
    return a + d / 2;
  }
  if (v.has_out) return angle_of(v.out);
  if (v.has_in) return angle_of(v.in);
  return 0;
}

// Every vertex of the path, in order: each subpath's start, every command end, and for a closed
// subpath the end of its closing segment.
std::vector<Vertex> path_vertices(const std::vector<Contour>& contours, const std::vector<std::vector<char>>* ends) {
  std::vector<Vertex> out;
  for (size_t ci = 0; ci < contours.size(); ++ci) {
    const Contour& c = contours[ci];
    if (c.points.empty()) continue;
    const size_t n = c.segment_count();
    auto is_vertex = [&](size_t i) { return !ends || i >= (*ends)[ci].size() || (*ends)[ci][i] != 0; };
    const Vec2 first = c.points[0], last = c.points.back();
    const bool closing_segment = c.closed && last != first;
    const Vec2 first_out = n > 0 ? start_tangent(contour_segment(c, 0)) : Vec2{};
    Vertex start;
    start.p = first;
    if (n > 0) start.has_out = true, start.out = first_out;
    out.push_back(start);
    for (size_t i = 0; i < n; ++i) {
      if (!is_vertex(i)) continue;
      const Cubic q = contour_segment(c, i);
      Vertex v;
      v.p = q[3];
      v.has_in = true;
      v.in = end_tangent(q);
      if (i + 1 < n) {
        v.has_out = true;
        v.out = start_tangent(contour_segment(c, i + 1));
      } else if (closing_segment) {
        v.has_out = true;
        v.out = first - last;
      } else if (c.closed) {
        v.has_out = n > 0;
        v.out = first_out;
      }
      out.push_back(v);
    }
    if (c.closed && n > 0) {
      // The end of the closing segment, back at the start.
      Vertex v;
      v.p = first;
      v.has_in = v.has_out = true;
      v.in = closing_segment ? first - last : end_tangent(contour_segment(c, n - 1));
      v.out = first_out;
      if (closing_segment) out.push_back(v);
      else out.back() = v;  // the last drawn segment already ends at the start
    }
  }
  return out;
}

// orient: "auto", "auto-start-reverse" or an angle (deg, rad, grad, turn); absent: 0. False: invalid.
bool parse_orient(std::string_view t, bool& automatic, bool& reverse_start, double& degrees) {
  t = trim(t);
  automatic = reverse_start = false;
  degrees = 0;
  if (t.empty()) return true;
  if (t == "auto" || t == "auto-start-reverse") {
    automatic = true;
    reverse_start = t == "auto-start-reverse";
    return true;
  }
  Cursor c(t);
  double v;
  if (read_number(c, v) != NumberStatus::Ok) return false;
  const std::string_view unit = trim(std::string_view(c.p, static_cast<size_t>(t.data() + t.size() - c.p)));
  if (unit.empty() || unit == "deg") degrees = v;
  else if (unit == "rad") degrees = v * 180 / kPi;
  else if (unit == "grad") degrees = v * 0.9;
  else if (unit == "turn") degrees = v * 360;
  else return false;
  return true;
}

Affine rotation(double degrees) {
  const double a = degrees * kPi / 180, cs = std::cos(a), sn = std::sin(a);
  return {cs, sn, -sn, cs, 0, 0};
}

}  // namespace

bool SceneBuilder::has_markers(const std::string& name, const ComputedStyle& style) const {
  if (!(name == "path" || name == "line" || name == "polyline" || name == "polygon")) return false;
  return !style.marker_start.empty() || !style.marker_mid.empty() || !style.marker_end.empty();
}

void SceneBuilder::render_markers(const std::vector<Contour>& contours, const Frame& f) {
  const std::vector<Vertex> vertices = path_vertices(contours, vertex_ends_);
  if (vertices.empty()) return;
  const double diag = std::sqrt((f.vp_w * f.vp_w + f.vp_h * f.vp_h) / 2);
  const double stroke_width = length_to_px(f.style.stroke_width, f.style.font_size, diag);
  auto marker_element = [&](const std::string& ref) -> pugi::xml_node {
    if (ref.empty()) return {};
    const std::string id = url_reference_id(ref);
    const auto it = id.empty() ? ids_.end() : ids_.find(id);
    if (it == ids_.end() || svg_element_name(it->second) != "marker") {
      warnings_.add("marker references a missing or non-<marker> element (ignored)");
      return {};
    }
    for (const pugi::xml_node& active : marker_stack_)
      if (active == it->second) return {};  // a marker inside its own content: not drawn again
    return it->second;
  };
  const pugi::xml_node start = marker_element(f.style.marker_start), mid = marker_element(f.style.marker_mid),
                       end = marker_element(f.style.marker_end);
  const auto* ends = vertex_ends_;
  vertex_ends_ = nullptr;  // the marker content's own shapes have their own vertices
  for (size_t k = 0; k < vertices.size(); ++k) {
    const pugi::xml_node m = k == 0 ? start : k + 1 == vertices.size() ? end : mid;
    if (!m) continue;
    const ComputedStyle ms = lineage_style(m);
    const double fs = ms.font_size;
    bool present = false;
    double mw = length_attr(m, "markerWidth", 3, f.vp_w, fs, &present);
    double mh = length_attr(m, "markerHeight", 3, f.vp_h, fs, &present);
    if (!(mw > 0) || !(mh > 0)) continue;
    bool automatic, reverse_start;
    double degrees;
    if (!parse_orient(m.attribute("orient").value(), automatic, reverse_start, degrees)) {
      warnings_.add("invalid marker orient ignored");
      automatic = reverse_start = false, degrees = 0;
    }
    double angle = automatic ? vertex_angle(vertices[k]) : degrees;
    if (reverse_start && k == 0) angle += 180;
    const bool user_units = trim(m.attribute("markerUnits").value()) == "userSpaceOnUse";
    const double scale = user_units ? 1 : stroke_width;
    if (!(scale > 0)) continue;
    Affine vb_ts;
    double content_w = mw, content_h = mh;
    if (const pugi::xml_attribute a = m.attribute("viewBox")) {
      ViewBox vb;
      const ViewBoxStatus st = parse_view_box(a.value(), vb);
      if (st == ViewBoxStatus::Empty) continue;
      if (st == ViewBoxStatus::Ok) {
        PreserveAspectRatio par;
        if (const pugi::xml_attribute p = m.attribute("preserveAspectRatio")) parse_preserve_aspect_ratio(p.value(), par);
        vb_ts = view_box_transform(vb, par, 0, 0, mw, mh);
        content_w = vb.w, content_h = vb.h;
      }
    }
    const Vec2 ref = vb_ts.apply({length_attr(m, "refX", 0, content_w, fs), length_attr(m, "refY", 0, content_h, fs)});
    const Affine base = f.ctm * Affine::translate(vertices[k].p.x, vertices[k].p.y) * rotation(angle) *
                        Affine::scale(scale, scale) * Affine::translate(-ref.x, -ref.y);
    Frame mf;
    mf.style = ms;
    mf.ctm = base * vb_ts;
    mf.vp_w = content_w;
    mf.vp_h = content_h;
    mf.has_context = true;
    mf.context_fill = f.style.fill;
    mf.context_stroke = f.style.stroke;
    marker_stack_.push_back(m);
    const size_t first_path = scene_.paths.size(), first_group = scene_.opacity_groups.size();
    render_children(m, mf, 1);
    if (!ms.overflow_visible)
      clip_drawn_to_rect(first_path, first_group, base, 0, 0, mw, mh, m.attribute("id").value());
    marker_stack_.pop_back();
  }
  vertex_ends_ = ends;
}

}  // namespace aniclipart::svg::detail
