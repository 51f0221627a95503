#include "svg/style.h"

#include <algorithm>
#include <cstdlib>
#include <array>
#include <cstring>

#include "aniclipart/svg/parse_color.h"
#include "svg/number_lexer.h"

namespace aniclipart::svg::detail {

namespace {

enum Prop {
  kFill, kFillOpacity, kFillRule, kStroke, kStrokeWidth, kStrokeOpacity, kStrokeLinecap, kStrokeLinejoin,
  kStrokeMiterlimit, kStrokeDasharray, kStrokeDashoffset, kOpacity, kColor, kDisplay, kVisibility,
  kStopColor, kStopOpacity, kFontSize, kFilter, kMask, kClipPath, kMarker, kMarkerStart, kMarkerMid,
  kMarkerEnd, kPaintOrder, kClipRule, kMaskType, kOverflow, kTransform, kTransformOrigin, kFontFamily,
  kFontWeight, kFontStyle, kTextAnchor, kLetterSpacing, kWordSpacing, kWritingMode, kImageRendering, kPropCount
};

const char* const kPropNames[kPropCount] = {
    "fill", "fill-opacity", "fill-rule", "stroke", "stroke-width", "stroke-opacity", "stroke-linecap",
    "stroke-linejoin", "stroke-miterlimit", "stroke-dasharray", "stroke-dashoffset", "opacity", "color",
    "display", "visibility", "stop-color", "stop-opacity", "font-size", "filter", "mask", "clip-path",
    "marker", "marker-start", "marker-mid", "marker-end", "paint-order", "clip-rule", "mask-type", "overflow", "transform",
    "transform-origin", "font-family", "font-weight", "font-style", "text-anchor", "letter-spacing", "word-spacing",
    "writing-mode", "image-rendering"};

int prop_index(std::string_view name) {
  for (int i = 0; i < kPropCount; ++i)
    if (name == kPropNames[i]) return i;
  return -1;
}

struct Winner {
  const std::string* value = nullptr;
  int tier = -1;
  int specificity = 0;
  size_t order = 0;
};

void offer(Winner& w, const std::string* value, int tier, int specificity, size_t order) {
  if (w.value == nullptr || tier > w.tier || (tier == w.tier && specificity > w.specificity) ||
      (tier == w.tier && specificity == w.specificity && order >= w.order)) {
    w = Winner{value, tier, specificity, order};
  }
}

bool parse_opacity(const std::string& v, double& out) {
  Cursor c(v);
  skip_ws(c);
  double x;
  if (read_number(c, x) != NumberStatus::Ok) return false;
  if (c.peek() == '%') {
    x /= 100;
    ++c.p;
  }
  skip_ws(c);
  if (!c.at_end()) return false;
  out = std::clamp(x, 0.0, 1.0);
  return true;
}

bool parse_nonneg_length(const std::string& v, Length& out) {
  Length l;
  if (parse_length(v, l) != LengthStatus::Ok || l.value < 0) return false;
  out = l;
  return true;
}

bool parse_dasharray(const std::string& v, std::vector<Length>& out) {
  if (trim(v) == "none") {
    out.clear();
    return true;
  }
  std::vector<Length> r;
  Cursor c(v);
  skip_ws(c);
  while (!c.at_end()) {
    const char* b = c.p;
    while (!c.at_end() && !is_ws(c.peek()) && c.peek() != ',') ++c.p;
    Length l;
    if (!parse_nonneg_length(std::string(b, c.p), l)) return false;
    r.push_back(l);
    skip_comma_ws(c);
  }
  if (r.empty()) return false;
  out = std::move(r);
  return true;
}

bool parse_simple_paint(std::string_view t, PaintSpec::Kind& kind, Rgba& color) {
  if (t == "none") {
    kind = PaintSpec::Kind::None;
    return true;
  }
  if (t == "context-fill" || t == "context-stroke") {
    kind = t == "context-fill" ? PaintSpec::Kind::ContextFill : PaintSpec::Kind::ContextStroke;
    return true;
  }
  if (iequals(t, "currentColor")) {
    kind = PaintSpec::Kind::CurrentColor;
    return true;
  }
  // An SVG 1.1 ICC colour specification ("#abc icc-color(...)") makes the value invalid, as in
  // librsvg and resvg (it is not in SVG 2 or CSS).
  const auto col = parse_color(t);
  if (!col) return false;
  kind = PaintSpec::Kind::Color;
  color = *col;
  return true;
}

// fill-rule and clip-rule: nonzero or evenodd.
bool parse_fill_rule(const std::string& v, FillRule& out) {
  if (v == "nonzero") out = FillRule::NonZero;
  else if (v == "evenodd") out = FillRule::EvenOdd;
  else return false;
  return true;
}

// paint-order: normal, or up to three distinct keywords of fill, stroke, markers; the missing
// ones follow in their normal order.
bool parse_paint_order(const std::string& v, std::array<PaintPart, 3>& out) {
  std::array<PaintPart, 3> order{};
  int n = 0;
  bool seen[3] = {false, false, false};
  std::string_view t = trim(v);
  if (t == "normal") {
    out = {PaintPart::Fill, PaintPart::Stroke, PaintPart::Markers};
    return true;
  }
  while (!t.empty()) {
    const size_t sp = t.find_first_of(" \t\r\n");
    const std::string_view tok = t.substr(0, sp);
    t = sp == std::string_view::npos ? std::string_view() : trim(t.substr(sp));
    PaintPart part;
    if (tok == "fill") part = PaintPart::Fill;
    else if (tok == "stroke") part = PaintPart::Stroke;
    else if (tok == "markers") part = PaintPart::Markers;
    else return false;
    if (seen[static_cast<int>(part)] || n == 3) return false;
    seen[static_cast<int>(part)] = true;
    order[n++] = part;
  }
  if (n == 0) return false;
  for (int k = 0; k < 3; ++k)
    if (!seen[k]) order[n++] = static_cast<PaintPart>(k);
  out = order;
  return true;
}

}  // namespace

bool is_known_property(const std::string& name) { return prop_index(name) >= 0; }

bool parse_paint(const std::string& text, PaintSpec& out) {
  const std::string_view t = trim(text);
  PaintSpec p;
  if (t.size() > 4 && iequals(t.substr(0, 4), "url(")) {
    const size_t close = t.find(')');
    if (close == std::string_view::npos) return false;
    std::string_view ref = trim(t.substr(4, close - 4));
    if (ref.size() >= 2 && (ref.front() == '"' || ref.front() == '\'') && ref.back() == ref.front())
      ref = trim(ref.substr(1, ref.size() - 2));
    if (ref.empty() || ref[0] != '#') {
      // External references are not followed; treated like a missing element.
      p.url = std::string(ref);
    } else {
      p.url = std::string(ref.substr(1));
    }
    p.kind = PaintSpec::Kind::Url;
    const std::string_view rest = trim(t.substr(close + 1));
    if (!rest.empty()) {
      if (!parse_simple_paint(rest, p.fallback, p.fallback_color)) return false;
      p.has_fallback = true;
    }
    out = p;
    return true;
  }
  if (!parse_simple_paint(t, p.kind, p.color)) return false;
  out = p;
  return true;
}

ComputedStyle compute_style(const ComputedStyle& parent, const pugi::xml_node& element, const Stylesheet& sheet,
                            Warnings& warnings) {
  ComputedStyle s = parent;
  // Reset the non-inherited properties to their initial values.
  s.opacity = 1;
  s.display = true;
  s.stop_color = ComputedStyle{}.stop_color;
  s.stop_opacity = 1;
  s.filter.clear();
  s.mask.clear();
  s.clip_path.clear();
  s.mask_type_alpha = false;
  s.overflow_visible = false;
  s.transform.reset();
  s.transform_origin.clear();

  std::array<Winner, kPropCount> win{};
  // Tier 0: presentation attributes.
  std::vector<std::string> attr_values;
  attr_values.reserve(8);
  for (pugi::xml_attribute a = element.first_attribute(); a; a = a.next_attribute()) {
    const int p = prop_index(a.name());
    if (p < 0) continue;
    attr_values.emplace_back(trim(a.value()));
  }
  {
    size_t k = 0;
    for (pugi::xml_attribute a = element.first_attribute(); a; a = a.next_attribute()) {
      const int p = prop_index(a.name());
      if (p < 0) continue;
      offer(win[p], &attr_values[k++], 0, 0, 0);
    }
  }
  // Tiers 1 and 3: style sheet rules.
  std::vector<MatchedDeclaration> matched;
  sheet.match(element, matched);
  for (const MatchedDeclaration& m : matched) {
    const int p = prop_index(m.decl->name);
    if (p >= 0) offer(win[p], &m.decl->value, m.decl->important ? 3 : 1, m.specificity, m.order);
  }
  // Tiers 2 and 4: the style attribute.
  std::vector<Declaration> inline_decls;
  if (const pugi::xml_attribute st = element.attribute("style")) inline_decls = parse_declarations(st.value());
  for (size_t k = 0; k < inline_decls.size(); ++k) {
    const int p = prop_index(inline_decls[k].name);
    if (p >= 0) offer(win[p], &inline_decls[k].value, inline_decls[k].important ? 4 : 2, 0, k);
  }

  // font-size first: em units of the other properties are resolved later against it.
  for (int p : {static_cast<int>(kFontSize)}) {
    if (!win[p].value) continue;
    const std::string& v = *win[p].value;
    if (v == "inherit") continue;
    Length l;
    if (parse_nonneg_length(v, l)) {
      if (l.unit == Length::Unit::Percent) s.font_size = parent.font_size * l.value / 100;
      else s.font_size = length_to_px(l, parent.font_size, parent.font_size);
    }
  }
  for (int p = 0; p < kPropCount; ++p) {
    if (!win[p].value || p == kFontSize) continue;
    const std::string& v = *win[p].value;
    bool ok = true;
    if (v == "inherit") {
      switch (p) {
        case kOpacity: s.opacity = parent.opacity; break;
        case kDisplay: s.display = parent.display; break;
        case kStopColor: s.stop_color = parent.stop_color; break;
        case kStopOpacity: s.stop_opacity = parent.stop_opacity; break;
        case kFilter: s.filter = parent.filter; break;
        case kMask: s.mask = parent.mask; break;
        case kClipPath: s.clip_path = parent.clip_path; break;
        case kMaskType: s.mask_type_alpha = parent.mask_type_alpha; break;
        case kOverflow: s.overflow_visible = parent.overflow_visible; break;
        default: break;  // inherited properties already hold the parent's value
      }
      continue;
    }
    switch (p) {
      case kFill: ok = parse_paint(v, s.fill); break;
      case kStroke: ok = parse_paint(v, s.stroke); break;
      case kFillOpacity: ok = parse_opacity(v, s.fill_opacity); break;
      case kStrokeOpacity: ok = parse_opacity(v, s.stroke_opacity); break;
      case kOpacity: ok = parse_opacity(v, s.opacity); break;
      case kStopOpacity: ok = parse_opacity(v, s.stop_opacity); break;
      case kFillRule: ok = parse_fill_rule(v, s.fill_rule); break;
      case kStrokeWidth:
        ok = parse_nonneg_length(v, s.stroke_width);
        if (!ok && v.find_first_not_of(" \t\r\n") != std::string::npos && trim(v)[0] == '-') {
          // A negative width disables the stroke (as librsvg and resvg do), it is not ignored.
          Length l;
          ok = parse_length(v, l) == LengthStatus::Ok;
          if (ok) s.stroke_width = Length{0, Length::Unit::None};
        }
        break;
      case kStrokeLinecap:
        if (v == "butt") s.cap = LineCap::Butt;
        else if (v == "round") s.cap = LineCap::Round;
        else if (v == "square") s.cap = LineCap::Square;
        else ok = false;
        break;
      case kStrokeLinejoin:
        if (v == "miter" || v == "miter-clip" || v == "arcs") s.join = LineJoin::Miter;
        else if (v == "round") s.join = LineJoin::Round;
        else if (v == "bevel") s.join = LineJoin::Bevel;
        else ok = false;
        break;
      case kStrokeMiterlimit: {
        double m;
        ok = parse_number_exact(v, m) == NumberStatus::Ok && m >= 1;
        if (ok) s.miter_limit = m;
        break;
      }
      case kStrokeDasharray: ok = parse_dasharray(v, s.dasharray); break;
      case kStrokeDashoffset: {
        Length l;
        ok = parse_length(v, l) == LengthStatus::Ok;
        if (ok) s.dash_offset = l;
        break;
      }
      case kColor: {
        const auto c = parse_color(v);
        if (c) s.color = *c;
        else if (!iequals(trim(v), "currentColor")) ok = false;
        break;
      }
      case kStopColor: {
        PaintSpec ps;
        ok = parse_simple_paint(trim(v), ps.kind, ps.color) && ps.kind != PaintSpec::Kind::None;
        if (ok) s.stop_color = ps;
        break;
      }
      case kDisplay: s.display = trim(v) != "none"; break;
      case kVisibility:
        if (v == "visible") s.visible = true;
        else if (v == "hidden" || v == "collapse") s.visible = false;
        else ok = false;
        break;
      case kFilter: s.filter = v == "none" ? "" : v; break;
      case kMask: s.mask = v == "none" ? "" : v; break;
      case kClipPath: s.clip_path = v == "none" ? "" : v; break;
      case kClipRule: ok = parse_fill_rule(v, s.clip_rule); break;
      case kMaskType:
        if (v == "alpha") s.mask_type_alpha = true;
        else if (v == "luminance") s.mask_type_alpha = false;
        else ok = false;
        break;
      case kFontFamily: s.font_family = v; break;
      case kFontWeight:
        if (v == "normal") s.font_weight = 400;
        else if (v == "bold") s.font_weight = 700;
        else if (v == "bolder") s.font_weight = parent.font_weight < 400 ? 400 : parent.font_weight < 600 ? 700 : 900;
        else if (v == "lighter") s.font_weight = parent.font_weight < 600 ? 100 : parent.font_weight < 800 ? 400 : 700;
        else {
          char* end = nullptr;
          const long w = std::strtol(v.c_str(), &end, 10);
          ok = end && *end == 0 && w >= 1 && w <= 1000;
          if (ok) s.font_weight = static_cast<int>(w);
        }
        break;
      case kFontStyle:
        if (v == "normal") s.font_italic = false;
        else if (v == "italic" || v == "oblique") s.font_italic = true;
        else ok = false;
        break;
      case kTextAnchor:
        if (v == "start") s.text_anchor = 0;
        else if (v == "middle") s.text_anchor = 1;
        else if (v == "end") s.text_anchor = 2;
        else ok = false;
        break;
      case kLetterSpacing:
      case kWordSpacing: {
        Length l{0, Length::Unit::None};
        ok = v == "normal" || parse_length(v, l) == LengthStatus::Ok;
        if (ok) (p == kLetterSpacing ? s.letter_spacing : s.word_spacing) = l;
        break;
      }
      case kWritingMode: s.vertical_text = v.rfind("tb", 0) == 0 || v.rfind("vertical", 0) == 0; break;
      case kTransform: s.transform = v; break;  // parsed by the element (an invalid list is ignored there)
      case kTransformOrigin: s.transform_origin = v; break;
      case kOverflow:
        if (v == "visible" || v == "auto") s.overflow_visible = true;
        else if (v == "hidden" || v == "scroll" || v == "clip") s.overflow_visible = false;
        else ok = false;
        break;
      case kMarker:  // the shorthand: all three; a CSS property only, not a presentation attribute
        if (win[p].tier > 0) s.marker_start = s.marker_mid = s.marker_end = v == "none" ? "" : v;
        break;
      case kMarkerStart: s.marker_start = v == "none" ? "" : v; break;
      case kMarkerMid: s.marker_mid = v == "none" ? "" : v; break;
      case kMarkerEnd: s.marker_end = v == "none" ? "" : v; break;
      case kPaintOrder: ok = parse_paint_order(v, s.paint_order); break;
      case kImageRendering:
        if (v == "optimizeSpeed" || v == "pixelated" || v == "crisp-edges") s.image_smooth = false;
        else if (v == "auto" || v == "optimizeQuality" || v == "smooth" || v == "high-quality") s.image_smooth = true;
        else ok = false;
        break;
      default: break;
    }
    if (!ok) warnings.add(std::string("invalid value for property '") + kPropNames[p] + "' ignored");
  }
  return s;
}

}  // namespace aniclipart::svg::detail
