// filter="url(#f)" with feGaussianBlur, feOffset, feFlood, feMerge, feComposite, feColorMatrix and
// feBlend (Inkscape's drop shadows, blurs, glows and colour effects): the element's content becomes
// a filtered group (Scene::filters); the renderers run the primitives (raster/filters.h,
// raster/rasterize_filtered.h). Other primitives: the element is drawn without its filter, with a
// warning. docs/svg.md "Filters".
#include <algorithm>
#include <cmath>
#include <string_view>

#include "aniclipart/core/error.h"
#include "aniclipart/svg/length.h"
#include "aniclipart/svg/parse_color.h"
#include "svg/scene_builder.h"
#include "svg/xml_names.h"

namespace aniclipart::svg::detail {
namespace {

// A property of a filter primitive: its style="" declaration, else its presentation attribute.
std::string primitive_property(const pugi::xml_node& el, const char* name) {
  const std::string_view style = el.attribute("style").value();
  size_t i = 0;
  std::string found;
  while (i < style.size()) {
    size_t semi = style.find(';', i);
    if (semi == std::string_view::npos) semi = style.size();
    const std::string_view decl = style.substr(i, semi - i);
    const size_t colon = decl.find(':');
    if (colon != std::string_view::npos && trim(decl.substr(0, colon)) == name)
      found = std::string(trim(decl.substr(colon + 1)));
    i = semi + 1;
  }
  if (!found.empty()) return found;
  return std::string(trim(el.attribute(name).value()));
}

// Numbers separated by white space and/or commas; false when any is malformed.
bool parse_numbers(std::string_view s, std::vector<double>& out) {
  out.clear();
  std::string t(s);
  for (char& c : t)
    if (c == ',') c = ' ';
  const char* p = t.c_str();
  while (*p) {
    while (*p == ' ' || *p == '\t' || *p == '\n' || *p == '\r') ++p;
    if (!*p) break;
    char* end = nullptr;
    const double v = std::strtod(p, &end);
    if (end == p || !std::isfinite(v)) return false;
    out.push_back(v);
    p = end;
  }
  return true;
}

bool is_supported_primitive(const std::string& n) {
  return n == "feGaussianBlur" || n == "feOffset" || n == "feFlood" || n == "feMerge" || n == "feComposite" ||
         n == "feColorMatrix" || n == "feBlend";
}

// feColorMatrix as its 4 × 5 matrix (row-major). A malformed value list gives the identity (SVG's
// error rule for this attribute, as librsvg and resvg).
std::vector<double> color_matrix(const std::string& type, const std::string& values, bool has_values) {
  std::vector<double> m = {1, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 1, 0};
  std::vector<double> v;
  const bool ok = parse_numbers(values, v);
  if (type == "saturate") {
    // Clamped to [0, 1] as SVG 1.1 specifies (and resvg does).
    const double s = std::clamp(has_values && ok && v.size() == 1 ? v[0] : 1.0, 0.0, 1.0);
    m = {0.213 + 0.787 * s, 0.715 - 0.715 * s, 0.072 - 0.072 * s, 0, 0,
         0.213 - 0.213 * s, 0.715 + 0.285 * s, 0.072 - 0.072 * s, 0, 0,
         0.213 - 0.213 * s, 0.715 - 0.715 * s, 0.072 + 0.928 * s, 0, 0,
         0, 0, 0, 1, 0};
  } else if (type == "hueRotate") {
    const double a = (has_values && ok && v.size() == 1 ? v[0] : 0) * M_PI / 180, c = std::cos(a), s = std::sin(a);
    m = {0.213 + c * 0.787 - s * 0.213, 0.715 - c * 0.715 - s * 0.715, 0.072 - c * 0.072 + s * 0.928, 0, 0,
         0.213 - c * 0.213 + s * 0.143, 0.715 + c * 0.285 + s * 0.140, 0.072 - c * 0.072 - s * 0.283, 0, 0,
         0.213 - c * 0.213 - s * 0.787, 0.715 - c * 0.715 + s * 0.715, 0.072 + c * 0.928 + s * 0.072, 0, 0,
         0, 0, 0, 1, 0};
  } else if (type == "luminanceToAlpha") {
    m = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0.2125, 0.7154, 0.0721, 0, 0};
  } else if (ok && v.size() == 20) {  // type="matrix" (the default)
    m = v;
  }
  return m;
}

}  // namespace

pugi::xml_node SceneBuilder::usable_filter(const std::string& value) {
  const pugi::xml_node filter = filter_reference(value);
  if (!filter) return {};
  // Every primitive must be one we run; otherwise the element is drawn unfiltered.
  for (pugi::xml_node c = filter.first_child(); c; c = c.next_sibling()) {
    if (c.type() != pugi::node_element) continue;
    const std::string n = svg_element_name(c);
    if (n.empty() || n == "desc" || n == "title" || n == "metadata") continue;
    if (!is_supported_primitive(n)) {
      warnings_.add("filter primitive <" + n + "> not supported: the element is drawn without its filter");
      return {};
    }
  }
  return filter;
}

void SceneBuilder::with_filter(const pugi::xml_node& el, const pugi::xml_node& filter, Frame& f, double opacity,
                               const std::function<void()>& content) {
  const size_t first_path = scene_.paths.size();
  opacity_stack_.push_back({el.attribute("id").value(), static_cast<float>(opacity), -1,
                            OpacityGroup::Role::Content, static_cast<int>(groups_.size())});
  content();
  const int group = opacity_stack_.back().index;
  opacity_stack_.pop_back();
  if (group < 0 || scene_.paths.size() == first_path) return;

  const Box bbox = user_bbox(first_path, f.ctm);  // user space
  auto attr = [&](const pugi::xml_node& n, const char* name) { return std::string(trim(n.attribute(name).value())); };
  const bool filter_obb = attr(filter, "filterUnits") != "userSpaceOnUse";
  const bool prim_obb = attr(filter, "primitiveUnits") == "objectBoundingBox";
  if ((filter_obb || prim_obb) && (bbox.empty() || !(bbox.width() > 0) || !(bbox.height() > 0))) {
    // objectBoundingBox units on an element without area: the filter is in error and the element
    // is not rendered.
    erase_from(first_path, static_cast<size_t>(group));
    return;
  }
  const double fs = f.style.font_size;
  // A coordinate of a region in user space: objectBoundingBox units are fractions (or
  // percentages) of the bbox; userSpaceOnUse are lengths against the viewport.
  auto coord = [&](const pugi::xml_node& n, const char* name, const char* fallback, bool obb, bool horizontal,
                   bool size, bool& present) {
    std::string v = attr(n, name);
    present = !v.empty();
    if (v.empty()) v = fallback;
    Length l;
    if (parse_length(v, l) != LengthStatus::Ok) {
      warnings_.add(str_cat("invalid filter ", name, " ignored"));
      parse_length(fallback, l);
      present = false;
    }
    const double extent = horizontal ? bbox.width() : bbox.height();
    const double origin = size ? 0 : (horizontal ? bbox.x0 : bbox.y0);
    if (obb) {
      const double frac = l.unit == Length::Unit::Percent ? l.value / 100 : l.value;
      return origin + frac * extent;
    }
    return length_to_px(l, fs, horizontal ? f.vp_w : f.vp_h);
  };
  bool present = false;
  const double rx = coord(filter, "x", "-10%", filter_obb, true, false, present);
  const double ry = coord(filter, "y", "-10%", filter_obb, false, false, present);
  const double rw = coord(filter, "width", "120%", filter_obb, true, true, present);
  const double rh = coord(filter, "height", "120%", filter_obb, false, true, present);
  if (!(rw > 0) || !(rh > 0)) {
    erase_from(first_path, static_cast<size_t>(group));  // an empty filter region shows nothing
    return;
  }
  // The region in canvas pixels (the bounding box of its corners under the ctm).
  Box region;
  for (const Vec2 c : {Vec2{rx, ry}, Vec2{rx + rw, ry}, Vec2{rx, ry + rh}, Vec2{rx + rw, ry + rh}})
    region.add(f.ctm.apply(c));
  const double scale_x = std::hypot(f.ctm.a, f.ctm.b), scale_y = std::hypot(f.ctm.c, f.ctm.d);

  Filter out;
  out.id = filter.attribute("id").value();
  std::vector<std::string> results;  // result names by primitive index
  const std::string filter_cif = primitive_property(filter, "color-interpolation-filters");
  auto input_of = [&](const std::string& in, int previous) -> int {
    if (in.empty()) return previous;
    if (in == "SourceGraphic") return FilterPrimitive::kSourceGraphic;
    if (in == "SourceAlpha") return FilterPrimitive::kSourceAlpha;
    for (int k = static_cast<int>(results.size()); k-- > 0;)
      if (results[static_cast<size_t>(k)] == in) return k;
    if (in != "BackgroundImage" && in != "BackgroundAlpha" && in != "FillPaint" && in != "StrokePaint")
      return previous;  // an unknown name: the previous result (as resvg and librsvg)
    warnings_.add("filter input '" + in + "' not supported (the previous result is used)");
    return previous;
  };
  for (pugi::xml_node c = filter.first_child(); c; c = c.next_sibling()) {
    if (c.type() != pugi::node_element) continue;
    const std::string n = svg_element_name(c);
    if (!is_supported_primitive(n)) continue;
    const int previous = out.primitives.empty() ? FilterPrimitive::kSourceGraphic
                                                : static_cast<int>(out.primitives.size()) - 1;
    FilterPrimitive p;
    std::string cif = primitive_property(c, "color-interpolation-filters");
    if (cif.empty() || cif == "inherit") cif = filter_cif;
    p.linear_rgb = cif != "sRGB";
    // Subregion: x, y, width, height in primitiveUnits; missing ones are the filter region's.
    bool px = false, py = false, pw = false, ph = false;
    const double sx = coord(c, "x", "0%", prim_obb, true, false, px);
    const double sy = coord(c, "y", "0%", prim_obb, false, false, py);
    const double sw = coord(c, "width", "100%", prim_obb, true, true, pw);
    const double sh = coord(c, "height", "100%", prim_obb, false, true, ph);
    if (px || py || pw || ph) {
      const double x0 = px ? sx : rx, y0 = py ? sy : ry, x1 = x0 + (pw ? sw : rw), y1 = y0 + (ph ? sh : rh);
      Box b;
      for (const Vec2 q : {Vec2{x0, y0}, Vec2{x1, y0}, Vec2{x0, y1}, Vec2{x1, y1}}) b.add(f.ctm.apply(q));
      p.has_subregion = true;
      p.sub_x0 = b.x0 - region.x0, p.sub_y0 = b.y0 - region.y0;
      p.sub_x1 = b.x1 - region.x0, p.sub_y1 = b.y1 - region.y0;
    }
    const double unit_x = prim_obb ? bbox.width() : 1, unit_y = prim_obb ? bbox.height() : 1;
    if (n == "feGaussianBlur") {
      p.type = FilterPrimitive::Type::GaussianBlur;
      p.inputs = {input_of(attr(c, "in"), previous)};
      std::vector<double> sd;
      if (!parse_numbers(attr(c, "stdDeviation"), sd) || sd.size() > 2) sd.clear();
      const double dx = sd.empty() ? 0 : sd[0], dy = sd.size() == 2 ? sd[1] : dx;
      // A negative value disables the blur (the result is the input), as resvg and browsers do.
      if (dx < 0 || dy < 0) warnings_.add("negative feGaussianBlur stdDeviation: no blur");
      p.std_dev_x = std::max(dx, 0.0) * unit_x * scale_x;
      p.std_dev_y = std::max(dy, 0.0) * unit_y * scale_y;
    } else if (n == "feOffset") {
      p.type = FilterPrimitive::Type::Offset;
      p.inputs = {input_of(attr(c, "in"), previous)};
      std::vector<double> v;
      const double dx = parse_numbers(attr(c, "dx"), v) && v.size() == 1 ? v[0] : 0;
      const double dy = parse_numbers(attr(c, "dy"), v) && v.size() == 1 ? v[0] : 0;
      p.offset = f.ctm.apply_linear({dx * unit_x, dy * unit_y});
    } else if (n == "feFlood") {
      p.type = FilterPrimitive::Type::Flood;
      const std::string color = primitive_property(c, "flood-color");
      Rgba rgba{0, 0, 0, 1};
      if (color == "currentColor") rgba = f.style.color;
      else if (!color.empty())
        if (const auto parsed = parse_color(color)) rgba = *parsed;
      const std::string op = primitive_property(c, "flood-opacity");
      double opacity = 1;
      Length l;
      if (!op.empty() && parse_length(op, l) == LengthStatus::Ok)
        opacity = l.unit == Length::Unit::Percent ? l.value / 100 : l.value;
      rgba.a *= static_cast<float>(std::clamp(opacity, 0.0, 1.0));
      p.flood = rgba;
    } else if (n == "feComposite") {
      p.type = FilterPrimitive::Type::Composite;
      p.inputs = {input_of(attr(c, "in"), previous), input_of(attr(c, "in2"), previous)};
      const std::string op = attr(c, "operator");
      using Op = FilterPrimitive::Operator;
      p.composite = op == "in" ? Op::In : op == "out" ? Op::Out : op == "atop" ? Op::Atop : op == "xor" ? Op::Xor
                    : op == "arithmetic" ? Op::Arithmetic : Op::Over;
      std::vector<double> v;
      double* ks[4] = {&p.k1, &p.k2, &p.k3, &p.k4};
      for (int k = 0; k < 4; ++k)
        if (parse_numbers(attr(c, ("k" + std::to_string(k + 1)).c_str()), v) && v.size() == 1) *ks[k] = v[0];
    } else if (n == "feColorMatrix") {
      p.type = FilterPrimitive::Type::ColorMatrix;
      p.inputs = {input_of(attr(c, "in"), previous)};
      p.matrix = color_matrix(attr(c, "type"), attr(c, "values"), c.attribute("values") != nullptr);
    } else if (n == "feBlend") {
      p.type = FilterPrimitive::Type::Blend;
      p.inputs = {input_of(attr(c, "in"), previous), input_of(attr(c, "in2"), previous)};
      const std::string m = attr(c, "mode");
      using B = FilterPrimitive::BlendMode;
      static const std::pair<const char*, B> kModes[] = {
          {"multiply", B::Multiply},     {"screen", B::Screen},          {"darken", B::Darken},
          {"lighten", B::Lighten},       {"overlay", B::Overlay},        {"color-dodge", B::ColorDodge},
          {"color-burn", B::ColorBurn},  {"hard-light", B::HardLight},   {"soft-light", B::SoftLight},
          {"difference", B::Difference}, {"exclusion", B::Exclusion},    {"hue", B::Hue},
          {"saturation", B::Saturation}, {"color", B::Color},            {"luminosity", B::Luminosity}};
      p.blend = B::Normal;
      for (const auto& [name, mode] : kModes)
        if (m == name) p.blend = mode;
      if (!m.empty() && m != "normal" && p.blend == B::Normal)
        warnings_.add("feBlend mode '" + m + "' not known (normal used)");
    } else {
      p.type = FilterPrimitive::Type::Merge;
      for (pugi::xml_node m = c.first_child(); m; m = m.next_sibling())
        if (m.type() == pugi::node_element && svg_element_name(m) == "feMergeNode")
          p.inputs.push_back(input_of(attr(m, "in"), previous));
    }
    out.primitives.push_back(std::move(p));
    results.push_back(attr(c, "result"));
  }
  if (out.primitives.empty()) {
    // A filter without primitives: the element is not rendered (transparent result).
    erase_from(first_path, static_cast<size_t>(group));
    return;
  }
  // The region relative to the control-point box of the emitted paths (canvas), which the
  // renderer measures again on the moving paths.
  Box points;
  for (size_t i = first_path; i < scene_.paths.size(); ++i)
    for (const Contour& c : scene_.paths[i].contours)
      for (const Vec2& v : c.points) points.add(v);
  out.grow_left = points.x0 - region.x0;
  out.grow_top = points.y0 - region.y0;
  out.grow_right = region.x1 - points.x1;
  out.grow_bottom = region.y1 - points.y1;
  scene_.filters.push_back(std::move(out));
  scene_.opacity_groups[static_cast<size_t>(group)].filter = static_cast<int>(scene_.filters.size()) - 1;
}

pugi::xml_node SceneBuilder::filter_reference(const std::string& value) {
  if (value.empty()) return {};
  const std::string id = url_reference_id(value);
  const auto it = id.empty() ? ids_.end() : ids_.find(id);
  if (it == ids_.end() || svg_element_name(it->second) != "filter") {
    warnings_.add("filter references a missing or non-<filter> element (ignored)");
    return {};
  }
  return it->second;
}

}  // namespace aniclipart::svg::detail
