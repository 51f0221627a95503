// SceneBuilder: pattern paint servers, expanded into geometry at import.
//
// A fill (or stroke) painted with a pattern becomes a host group holding one instance of the
// pattern's content per tile that meets the element (each instance clipped to its tile when it
// spills out), masked by the element's own fill (or stroke) as an opaque alpha mask. The host's
// opacity is the fill-/stroke-opacity. The tiles are ordinary paths: they move with the mesh.
#include <algorithm>
#include <cmath>

#include "aniclipart/core/error.h"
#include "aniclipart/svg/document_size.h"
#include "aniclipart/svg/geometry.h"
#include "aniclipart/svg/length.h"
#include "aniclipart/svg/parse_transform.h"
#include "svg/number_lexer.h"
#include "svg/scene_builder.h"
#include "svg/xml_names.h"

namespace aniclipart::svg::detail {

namespace {

// Tile counts above which a pattern is not expanded (each tile copies the content): per element,
// and for the whole document (nested patterns multiply; the budget bounds the expansion).
constexpr double kMaxPatternTiles = 4096;
constexpr double kMaxDocumentPatternTiles = 16384;

}  // namespace

pugi::xml_node SceneBuilder::pattern_of(const PaintSpec& spec) const {
  if (spec.kind != PaintSpec::Kind::Url) return {};
  const auto it = ids_.find(spec.url);
  if (it == ids_.end() || svg_element_name(it->second) != "pattern") return {};
  if (it->second.attribute("aniclipart:picture")) return {};  // a picture paint (resolve_paint)
  return it->second;
}

// Emits the element part by part in its paint-order (fill, stroke, markers by default): a part
// painted with a pattern becomes a pattern host; fill and stroke painted in that order without
// patterns stay one path. With several parts and element opacity below 1, the parts share one
// opacity group.
void SceneBuilder::emit_parts(const pugi::xml_node& el, const std::string& name, const std::vector<Contour>& contours,
                              const Frame& f) {
  const pugi::xml_node fill_pattern = pattern_of(f.style.fill), stroke_pattern = pattern_of(f.style.stroke);
  const bool markers = has_markers(name, f.style);
  const auto& order = f.style.paint_order;
  int fill_at = 0, stroke_at = 0;
  for (int k = 0; k < 3; ++k) {
    if (order[k] == PaintPart::Fill) fill_at = k;
    if (order[k] == PaintPart::Stroke) stroke_at = k;
  }
  const bool together = !fill_pattern && !stroke_pattern && stroke_at == fill_at + 1;
  const bool pushed = f.style.opacity < 1 && (markers || !together);
  if (pushed)
    opacity_stack_.push_back({el.attribute("id").value(), static_cast<float>(f.style.opacity), -1,
                              OpacityGroup::Role::Content, static_cast<int>(groups_.size())});
  Frame part = f;
  if (pushed) part.style.opacity = 1;
  PaintSpec none;
  none.kind = PaintSpec::Kind::None;
  PaintSpec black;
  black.kind = PaintSpec::Kind::Color;
  black.color = Rgba{0, 0, 0, 1};
  for (int k = 0; k < 3; ++k) {
    if (order[k] == PaintPart::Markers) {
      if (markers) render_markers(contours, part);
      continue;
    }
    const bool is_fill = order[k] == PaintPart::Fill;
    if (together) {
      if (is_fill) emit_plain(el, name, contours, part);
      continue;
    }
    Frame p = part;
    (is_fill ? p.style.stroke : p.style.fill) = none;
    const pugi::xml_node pattern = is_fill ? fill_pattern : stroke_pattern;
    if (!pattern) {
      emit_plain(el, name, contours, p);
      continue;
    }
    Frame mask = p;
    const PaintSpec& spec = is_fill ? f.style.fill : f.style.stroke;
    if (is_fill) {
      mask.style.fill = black;
      mask.style.fill_opacity = 1;
    } else {
      mask.style.stroke = black;
      mask.style.stroke_opacity = 1;
    }
    const double diag = std::sqrt((f.vp_w * f.vp_w + f.vp_h * f.vp_h) / 2);
    const double grow = is_fill ? 0 : 0.5 * length_to_px(f.style.stroke_width, f.style.font_size, diag);
    if (!render_pattern_host(pattern, is_fill ? f.style.fill_opacity : f.style.stroke_opacity, el, name, contours, f,
                             mask, grow) &&
        spec.has_fallback) {
      PaintSpec& target = is_fill ? p.style.fill : p.style.stroke;
      target.kind = spec.fallback;
      target.color = spec.fallback_color;
      emit_plain(el, name, contours, p);
    }
  }
  if (pushed) opacity_stack_.pop_back();
}

bool SceneBuilder::render_pattern_host(const pugi::xml_node& pattern, double paint_opacity,
                                       const pugi::xml_node& el, const std::string& name,
                                       const std::vector<Contour>& contours, const Frame& f, const Frame& mask_frame,
                                       double grow) {
  for (const pugi::xml_node& active : pattern_stack_)
    if (active == pattern) {
      warnings_.add("recursive <pattern> reference ignored");
      return true;
    }
  // The href chain: attributes from the first element that has them, children likewise.
  std::vector<pugi::xml_node> chain{pattern};
  while (chain.size() < 64) {
    const std::string_view h = trim(href_of(chain.back()));
    if (h.size() < 2 || h[0] != '#') break;
    const auto it = ids_.find(std::string(h.substr(1)));
    if (it == ids_.end() || svg_element_name(it->second) != "pattern") break;
    if (std::find(chain.begin(), chain.end(), it->second) != chain.end()) break;
    chain.push_back(it->second);
  }
  auto attr = [&](const char* n) -> pugi::xml_attribute {
    for (const auto& p : chain)
      if (const pugi::xml_attribute a = p.attribute(n)) return a;
    return {};
  };
  pugi::xml_node content = pattern;
  for (const auto& p : chain) {
    bool has = false;
    for (pugi::xml_node c = p.first_child(); c && !has; c = c.next_sibling()) has = c.type() == pugi::node_element;
    if (has) {
      content = p;
      break;
    }
  }
  const Box bbox = contours_bbox(contours);
  const bool units_user = trim(attr("patternUnits").value()) == "userSpaceOnUse";
  const bool content_obb = trim(attr("patternContentUnits").value()) == "objectBoundingBox";
  const double fs = f.style.font_size;
  // x, y, width, height: user lengths (percentages of the viewport), or fractions of the box.
  auto len = [&](const char* n, double percent_base, double box_size) {
    const pugi::xml_attribute a = attr(n);
    Length l;
    if (!a || parse_length(a.value(), l) != LengthStatus::Ok) return 0.0;
    if (units_user) return length_to_px(l, fs, percent_base);
    return (l.unit == Length::Unit::Percent ? l.value / 100 : l.value) * box_size;
  };
  const bool need_box = !units_user || (content_obb && !attr("viewBox"));
  if (need_box && (bbox.empty() || !(bbox.width() > 0) || !(bbox.height() > 0))) {
    return false;  // objectBoundingBox units on an element without area: an invalid paint
  }
  double x = len("x", f.vp_w, bbox.width()), y = len("y", f.vp_h, bbox.height());
  const double w = len("width", f.vp_w, bbox.width()), h = len("height", f.vp_h, bbox.height());
  if (!units_user) x += bbox.x0, y += bbox.y0;
  if (!(w > 0) || !(h > 0)) return true;  // a pattern with no tile paints nothing
  Affine pt;
  if (const pugi::xml_attribute a = attr("patternTransform")) {
    if (!parse_transform(a.value(), pt)) warnings_.add("invalid patternTransform ignored");
  }
  if (!(std::fabs(pt.det()) > 0)) return true;
  Affine content_ts;
  if (const pugi::xml_attribute a = attr("viewBox")) {
    ViewBox vb;
    if (parse_view_box(a.value(), vb) != ViewBoxStatus::Ok) return true;
    PreserveAspectRatio par;
    if (const pugi::xml_attribute p = attr("preserveAspectRatio")) parse_preserve_aspect_ratio(p.value(), par);
    content_ts = view_box_transform(vb, par, 0, 0, w, h);
  } else if (content_obb) {
    content_ts = Affine::scale(bbox.width(), bbox.height());
  }
  // The tiles that meet the element's box (grown by half the stroke width for strokes), in pattern space.
  Box area = bbox;
  area.x0 -= grow, area.y0 -= grow, area.x1 += grow, area.y1 += grow;
  const Affine to_pattern = pt.inverse();
  Box pa;
  for (Vec2 c : {Vec2{area.x0, area.y0}, Vec2{area.x1, area.y0}, Vec2{area.x0, area.y1}, Vec2{area.x1, area.y1}})
    pa.add(to_pattern.apply(c));
  const double i0 = std::floor((pa.x0 - x) / w), i1 = std::ceil((pa.x1 - x) / w);
  const double j0 = std::floor((pa.y0 - y) / h), j1 = std::ceil((pa.y1 - y) / h);
  const double tiles = (i1 - i0) * (j1 - j0);
  if (tiles > kMaxPatternTiles) {
    warnings_.add(str_cat("pattern with more than ", kMaxPatternTiles, " tiles on one element not drawn"));
    return false;  // the fallback paint, if any
  }
  if (pattern_tiles_ + tiles > kMaxDocumentPatternTiles) {
    warnings_.add(str_cat("pattern tiles beyond ", kMaxDocumentPatternTiles, " in the document not drawn"));
    return false;
  }
  pattern_tiles_ += tiles;
  const bool clip_tiles = !lineage_style(pattern).overflow_visible;
  const size_t first_path = scene_.paths.size(), first_group = scene_.opacity_groups.size();
  const int depth = static_cast<int>(groups_.size());
  pattern_stack_.push_back(pattern);
  opacity_stack_.push_back({"", static_cast<float>(paint_opacity), -1, OpacityGroup::Role::Content, depth});
  const ComputedStyle content_style = lineage_style(content);
  for (double j = j0; j < j1; ++j)
    for (double i = i0; i < i1; ++i) {
      const Affine tile = f.ctm * pt * Affine::translate(x + i * w, y + j * h);
      Frame tf;
      tf.style = content_style;
      tf.ctm = tile * content_ts;
      tf.vp_w = f.vp_w;
      tf.vp_h = f.vp_h;
      const size_t tile_path = scene_.paths.size(), tile_group = scene_.opacity_groups.size();
      render_children(content, tf, 1);
      if (clip_tiles) clip_drawn_to_rect(tile_path, tile_group, tile, 0, 0, w, h, pattern.attribute("id").value());
    }
  if (scene_.paths.size() > first_path) {
    opacity_stack_.push_back({pattern.attribute("id").value(), 1, -1, OpacityGroup::Role::MaskAlpha, depth});
    const size_t mask_first = scene_.paths.size();
    emit_plain(el, name, contours, mask_frame);
    opacity_stack_.pop_back();
    if (scene_.paths.size() == mask_first) erase_from(first_path, first_group);
  }
  opacity_stack_.pop_back();
  pattern_stack_.pop_back();
  return true;
}

}  // namespace aniclipart::svg::detail
