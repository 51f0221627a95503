// SceneBuilder: basic shapes and paths to svg::Path (geometry, paints, stroke style).
#include <cmath>
#include <cstring>

#include "aniclipart/core/error.h"
#include "aniclipart/svg/geometry.h"
#include "aniclipart/svg/parse_path_data.h"
#include "aniclipart/svg/shapes.h"
#include "svg/number_lexer.h"
#include "svg/scene_builder.h"

namespace aniclipart::svg::detail {

void SceneBuilder::render_shape(const pugi::xml_node& el, const std::string& name, const Frame& f) {
  const double fs = f.style.font_size;
  const double diag = std::sqrt((f.vp_w * f.vp_w + f.vp_h * f.vp_h) / 2);
  std::vector<Contour> contours;
  PathData pd;
  if (name == "path") {
    const pugi::xml_attribute d = el.attribute("d");
    if (!d) return;
    pd = parse_path_data(d.value());
    if (pd.out_of_range)
      fail(el, str_cat("number out of range or not finite in path data at offset ", pd.error_offset));
    if (!pd.error.empty()) warnings_.add("malformed path data (" + pd.error + "): drawn up to the error");
    contours = std::move(pd.contours);
  } else if (name == "rect") {
    const double x = length_attr(el, "x", 0, f.vp_w, fs), y = length_attr(el, "y", 0, f.vp_h, fs);
    const double w = length_attr(el, "width", 0, f.vp_w, fs), h = length_attr(el, "height", 0, f.vp_h, fs);
    bool has_rx = false, has_ry = false;
    double rx = length_attr(el, "rx", 0, f.vp_w, fs, &has_rx);
    double ry = length_attr(el, "ry", 0, f.vp_h, fs, &has_ry);
    if (has_rx && rx < 0) has_rx = false, rx = 0;
    if (has_ry && ry < 0) has_ry = false, ry = 0;
    if (has_rx && rx < 0) has_rx = false;  // negative: invalid, so auto (SVG 2), as librsvg and resvg
    if (has_ry && ry < 0) has_ry = false;
    if (has_rx && !has_ry) ry = rx;
    if (has_ry && !has_rx) rx = ry;
    contours = rect_contours(x, y, w, h, rx, ry);
  } else if (name == "circle") {
    const double r = length_attr(el, "r", 0, diag, fs);
    contours = ellipse_contours(length_attr(el, "cx", 0, f.vp_w, fs), length_attr(el, "cy", 0, f.vp_h, fs), r, r);
  } else if (name == "ellipse") {
    bool has_rx = false, has_ry = false;
    double rx = length_attr(el, "rx", 0, f.vp_w, fs, &has_rx);
    double ry = length_attr(el, "ry", 0, f.vp_h, fs, &has_ry);
    if (has_rx && rx < 0) has_rx = false;  // negative: invalid, so auto (SVG 2), as librsvg and resvg
    if (has_ry && ry < 0) has_ry = false;
    if (has_rx && !has_ry) ry = rx;
    if (has_ry && !has_rx) rx = ry;
    contours = ellipse_contours(length_attr(el, "cx", 0, f.vp_w, fs), length_attr(el, "cy", 0, f.vp_h, fs), rx, ry);
  } else if (name == "line") {
    contours = line_contours(length_attr(el, "x1", 0, f.vp_w, fs), length_attr(el, "y1", 0, f.vp_h, fs),
                             length_attr(el, "x2", 0, f.vp_w, fs), length_attr(el, "y2", 0, f.vp_h, fs));
  } else {  // polyline, polygon
    bool error = false, out_of_range = false;
    contours = poly_contours(el.attribute("points").value(), name == "polygon", error, out_of_range);
    if (out_of_range) fail(el, "number out of range or not finite in attribute points");
    if (error) warnings_.add("malformed points list: drawn up to the error");
  }
  if (contours.empty()) return;
  // Path data drops contours of a lone moveto, so vertex_ends pairs with contours one to one.
  vertex_ends_ = name == "path" && pd.vertex_ends.size() == contours.size() ? &pd.vertex_ends : nullptr;
  emit(el, name, std::move(contours), f);
  vertex_ends_ = nullptr;
}

namespace {
// The objectBoundingBox box as librsvg 2.54 computes it: the tight box of the geometry in device
// space mapped back to user space as an axis-aligned box. This equals the tight user-space box when
// the CTM has no rotation or skew, and is larger otherwise (checked against rsvg-convert).
Box rsvg_bbox(const std::vector<Contour>& user, const Affine& ctm) {
  if (ctm.b == 0 && ctm.c == 0) return contours_bbox(user);
  if (ctm.det() == 0) return Box{};
  Box device;
  for (const Contour& c : user) {
    if (c.points.empty()) continue;
    device.add(ctm.apply(c.points[0]));
    for (size_t i = 0; i < c.segment_count(); ++i) {
      Cubic q = contour_segment(c, i);
      for (Vec2& p : q) p = ctm.apply(p);
      device.add(cubic_bbox(q));
    }
  }
  if (device.empty()) return device;
  const Affine inv = ctm.inverse();
  Box b;
  for (Vec2 corner : {Vec2{device.x0, device.y0}, Vec2{device.x1, device.y0}, Vec2{device.x0, device.y1},
                      Vec2{device.x1, device.y1}})
    b.add(inv.apply(corner));
  return b;
}
}  // namespace

Paint SceneBuilder::resolve_paint(const PaintSpec& spec, double opacity, const std::vector<Contour>& user,
                                  const Frame& f) {
  if (spec.kind == PaintSpec::Kind::ContextFill || spec.kind == PaintSpec::Kind::ContextStroke) {
    // SVG 2 context paints: the fill / stroke of the element a marker is drawn on, or of the <use>.
    if (!f.has_context) return Paint{};
    PaintSpec resolved = spec.kind == PaintSpec::Kind::ContextFill ? f.context_fill : f.context_stroke;
    if (resolved.kind == PaintSpec::Kind::ContextFill || resolved.kind == PaintSpec::Kind::ContextStroke)
      return Paint{};
    return resolve_paint(resolved, opacity, user, f);
  }
  Paint p;
  p.opacity = static_cast<float>(opacity);
  auto simple = [&](PaintSpec::Kind k, const Rgba& c) {
    if (k == PaintSpec::Kind::Color) {
      p.kind = Paint::Kind::Solid;
      p.color = c;
    } else if (k == PaintSpec::Kind::CurrentColor) {
      p.kind = Paint::Kind::Solid;
      p.color = f.style.color;
    } else {
      p.kind = Paint::Kind::None;
    }
  };
  if (spec.kind != PaintSpec::Kind::Url) {
    simple(spec.kind, spec.color);
    return p;
  }
  const auto it = ids_.find(spec.url);
  if (it != ids_.end() && is_gradient_element(it->second)) {
    Gradient g;
    Rgba solid;
    const GradientOutcome o =
        resolve_gradient(it->second, rsvg_bbox(user, f.ctm), f.ctm, f.vp_w, f.vp_h, ids_, sheet_, warnings_, g, solid);
    if (o == GradientOutcome::Gradient) {
      p.kind = Paint::Kind::Gradient;
      p.gradient = std::move(g);
    } else if (o == GradientOutcome::Solid) {
      p.kind = Paint::Kind::Solid;
      p.color = solid;
    } else if (spec.has_fallback) {
      // A gradient that paints nothing (no stops, or objectBoundingBox on a flat box) is an
      // invalid paint server: the fallback is used (as librsvg and resvg do).
      simple(spec.fallback, spec.fallback_color);
    }
    return p;
  }
  if (it != ids_.end() && it->second.attribute("aniclipart:picture") && picture_paint(it->second, f.ctm, p)) return p;
  if (it != ids_.end()) {
    const char* n = it->second.name();
    if (std::strncmp(n, "svg:", 4) == 0) n += 4;
    warnings_.add(std::string("paint server <") + n + "> not supported (fallback colour or none used)");
  } else {
    warnings_.add("paint references a missing element (fallback colour or none used)");
  }
  if (spec.has_fallback) simple(spec.fallback, spec.fallback_color);
  return p;
}

void SceneBuilder::emit(const pugi::xml_node& el, const std::string& name, std::vector<Contour> contours,
                        const Frame& f) {
  if (emitting_clip_) {
    emit_plain(el, name, std::move(contours), f);
    return;
  }
  const bool patterns = pattern_of(f.style.fill) || pattern_of(f.style.stroke);
  if (!f.style.visible) {
    Frame hidden = f;  // hidden: the geometry is kept, nothing is painted (markers neither)
    if (patterns) hidden.style.fill.kind = hidden.style.stroke.kind = PaintSpec::Kind::None;
    emit_plain(el, name, std::move(contours), hidden);
    return;
  }
  const auto& order = f.style.paint_order;
  const bool normal_order = order[0] == PaintPart::Fill && order[1] == PaintPart::Stroke;
  if (patterns || has_markers(name, f.style) || !normal_order) {
    emit_parts(el, name, contours, f);
    return;
  }
  emit_plain(el, name, std::move(contours), f);
}

void SceneBuilder::emit_plain(const pugi::xml_node& el, const std::string& name, std::vector<Contour> contours,
                              const Frame& f) {
  Path path;
  path.id = el.attribute("id").value();
  path.element = name;
  if (name == "path")
    if (const pugi::xml_attribute a = el.attribute("aniclipart:element")) path.element = a.value();
  path.groups = groups_;
  path.fill = resolve_paint(f.style.fill, f.style.fill_opacity, contours, f);
  path.stroke = resolve_paint(f.style.stroke, f.style.stroke_opacity, contours, f);
  path.fill_rule = f.style.fill_rule;
  if (emitting_clip_) {
    // A clipPath child: only its geometry and clip-rule count.
    path.fill = Paint{};
    path.fill.kind = Paint::Kind::Solid;
    path.fill.color = Rgba{0, 0, 0, 1};
    path.stroke = Paint{};
    path.fill_rule = f.style.clip_rule;
  }
  if (!f.style.visible) {
    // visibility:hidden keeps the geometry (for rigging) but paints nothing.
    path.fill.kind = Paint::Kind::None;
    path.stroke.kind = Paint::Kind::None;
    path.fill.gradient = Gradient{};
    path.stroke.gradient = Gradient{};
    path.fill.color = path.stroke.color = Rgba{};  // unused by kind None (and so not written)
  }

  const bool identity = f.ctm == Affine{};
  const double lim = options_.max_coordinate;
  for (Contour& c : contours) {
    points_ += c.points.size();
    for (Vec2& p : c.points) {
      if (!identity) p = f.ctm.apply(p);
      if (!(std::fabs(p.x) <= lim) || !(std::fabs(p.y) <= lim))
        fail(el, str_cat("coordinates out of range (", p.x, ", ", p.y, "): the limit is ", lim, " pixels"));
    }
  }
  if (points_ > options_.max_points)
    fail(el, str_cat("the document has more than ", options_.max_points, " Bézier points"));
  path.contours = std::move(contours);

  const double diag = std::sqrt((f.vp_w * f.vp_w + f.vp_h * f.vp_h) / 2);
  const double scale = identity ? 1.0 : std::sqrt(std::fabs(f.ctm.det()));
  const double fs = f.style.font_size;
  StrokeStyle& ss = path.stroke_style;
  ss.width = length_to_px(f.style.stroke_width, fs, diag) * scale;
  ss.cap = f.style.cap;
  ss.join = f.style.join;
  ss.miter_limit = f.style.miter_limit;
  double dash_sum = 0;
  for (const Length& l : f.style.dasharray) {
    ss.dashes.push_back(length_to_px(l, fs, diag) * scale);
    dash_sum += ss.dashes.back();
  }
  if (!(dash_sum > 0)) ss.dashes.clear();
  if (ss.dashes.size() % 2 == 1) {
    const size_t n = ss.dashes.size();
    for (size_t i = 0; i < n; ++i) ss.dashes.push_back(ss.dashes[i]);
  }
  ss.dash_offset = ss.dashes.empty() ? 0 : length_to_px(f.style.dash_offset, fs, diag) * scale;
  if (!std::isfinite(ss.width) || !std::isfinite(ss.dash_offset) || !std::isfinite(dash_sum))
    fail(el, "stroke width or dashes out of range");
  path.opacity = emitting_clip_ ? 1.0f : static_cast<float>(f.style.opacity);
  path.opacity_group = materialize_opacity_groups();
  scene_.paths.push_back(std::move(path));
}

}  // namespace aniclipart::svg::detail
