#include "svg/gradients.h"

#include <algorithm>
#include <cmath>
#include <string_view>
#include <vector>

#include "aniclipart/svg/length.h"
#include "aniclipart/svg/parse_transform.h"
#include "svg/number_lexer.h"
#include "svg/style.h"
#include "svg/xml_names.h"

namespace aniclipart::svg::detail {

namespace {

// The href chain starting at `el`, cycle-safe.
std::vector<pugi::xml_node> chain_of(const pugi::xml_node& el, const IdMap& ids, Warnings& warnings) {
  std::vector<pugi::xml_node> chain{el};
  while (chain.size() < 64) {
    std::string_view h = trim(href_of(chain.back()));
    if (h.empty() || h[0] != '#') break;
    auto it = ids.find(std::string(h.substr(1)));
    if (it == ids.end() || !is_gradient_element(it->second)) break;
    if (std::find(chain.begin(), chain.end(), it->second) != chain.end()) {
      warnings.add("gradient href cycle (broken at the repeated element)");
      break;
    }
    chain.push_back(it->second);
  }
  return chain;
}

// First value of attribute `name` along the chain; `same_type` restricts to elements of el's type.
const char* lookup(const std::vector<pugi::xml_node>& chain, const char* name, bool same_type) {
  const std::string type = svg_element_name(chain[0]);
  for (const auto& n : chain) {
    if (same_type && svg_element_name(n) != type) continue;
    if (const auto a = n.attribute(name)) return a.value();
  }
  return nullptr;
}

}  // namespace

bool is_gradient_element(const pugi::xml_node& el) {
  const std::string n = svg_element_name(el);
  return n == "linearGradient" || n == "radialGradient";
}

GradientOutcome resolve_gradient(const pugi::xml_node& el, const Box& bbox, const Affine& ctm, double vp_w,
                                 double vp_h, const IdMap& ids, const Stylesheet& sheet, Warnings& warnings,
                                 Gradient& out, Rgba& solid) {
  const std::vector<pugi::xml_node> chain = chain_of(el, ids, warnings);
  Gradient g;
  g.type = svg_element_name(el) == "radialGradient" ? Gradient::Type::Radial : Gradient::Type::Linear;
  g.id = el.attribute("aniclipart:id") ? el.attribute("aniclipart:id").value() : el.attribute("id").value();

  const char* units = lookup(chain, "gradientUnits", false);
  const bool bbox_units = !(units && trim(units) == "userSpaceOnUse");
  const char* spread = lookup(chain, "spreadMethod", false);
  if (spread && trim(spread) == "reflect") g.spread = Spread::Reflect;
  else if (spread && trim(spread) == "repeat") g.spread = Spread::Repeat;

  Affine gt;
  if (const char* t = lookup(chain, "gradientTransform", false)) {
    if (!parse_transform(t, gt)) warnings.add("invalid gradientTransform ignored");
  }

  // Stops: from the first element of the chain that has any.
  pugi::xml_node stops_owner;
  for (const auto& n : chain) {
    for (pugi::xml_node c = n.first_child(); c; c = c.next_sibling())
      if (c.type() == pugi::node_element && svg_element_name(c) == "stop") {
        stops_owner = n;
        break;
      }
    if (stops_owner) break;
  }
  if (!stops_owner) return GradientOutcome::None;
  // The stops inherit from the gradient element's own ancestors (color for currentColor, …).
  std::vector<pugi::xml_node> lineage;
  for (pugi::xml_node a = stops_owner; a && a.type() == pugi::node_element; a = a.parent()) lineage.push_back(a);
  ComputedStyle owner_style;
  for (auto it = lineage.rbegin(); it != lineage.rend(); ++it) owner_style = compute_style(owner_style, *it, sheet, warnings);
  double last = 0;
  for (pugi::xml_node c = stops_owner.first_child(); c; c = c.next_sibling()) {
    if (c.type() != pugi::node_element || svg_element_name(c) != "stop") continue;
    const ComputedStyle st = compute_style(owner_style, c, sheet, warnings);
    GradientStop s;
    double off = 0;
    Length l;
    if (c.attribute("offset") && parse_length(c.attribute("offset").value(), l) == LengthStatus::Ok &&
        (l.unit == Length::Unit::None || l.unit == Length::Unit::Percent)) {
      off = l.unit == Length::Unit::Percent ? l.value / 100 : l.value;
    }
    off = std::clamp(off, 0.0, 1.0);
    off = std::max(off, last);
    last = off;
    s.offset = off;
    s.color = st.stop_color.kind == PaintSpec::Kind::CurrentColor ? st.color : st.stop_color.color;
    s.color.a = s.color.a * static_cast<float>(st.stop_opacity);
    g.stops.push_back(s);
  }

  // Geometry. Lengths: fractions of the box with objectBoundingBox, else user units with
  // percentages of the viewport (x: width, y: height, r: normalized diagonal).
  const double diag = std::sqrt((vp_w * vp_w + vp_h * vp_h) / 2);
  auto coord = [&](const char* name, const char* fallback, int axis) {
    const char* v = lookup(chain, name, true);
    Length l;
    if (!v || parse_length(v, l) != LengthStatus::Ok) {
      if (!fallback || parse_length(fallback, l) != LengthStatus::Ok) return 0.0;
    }
    if (bbox_units) return l.unit == Length::Unit::Percent ? l.value / 100 : l.value;
    const double base = axis == 0 ? vp_w : axis == 1 ? vp_h : diag;
    return length_to_px(l, 12, base);
  };
  if (g.type == Gradient::Type::Linear) {
    g.p0 = {coord("x1", "0%", 0), coord("y1", "0%", 1)};
    g.p1 = {coord("x2", "100%", 0), coord("y2", "0%", 1)};
  } else {
    g.center = {coord("cx", "50%", 0), coord("cy", "50%", 1)};
    g.radius = coord("r", "50%", 2);
    const char* fx = lookup(chain, "fx", true);
    const char* fy = lookup(chain, "fy", true);
    g.focal = {fx ? coord("fx", "50%", 0) : g.center.x, fy ? coord("fy", "50%", 1) : g.center.y};
    g.focal_radius = coord("fr", "0%", 2);
    if (g.radius < 0) g.radius = 0;
    if (g.focal_radius < 0) g.focal_radius = 0;
  }

  Affine space = gt;
  if (bbox_units) {
    if (bbox.empty() || bbox.width() == 0 || bbox.height() == 0) return GradientOutcome::None;
    space = Affine{bbox.width(), 0, 0, bbox.height(), bbox.x0, bbox.y0} * gt;
  }
  g.to_canvas = ctm == Affine{} ? space : ctm * space;

  const bool degenerate = g.type == Gradient::Type::Linear ? (g.p0 == g.p1) : (g.radius == 0);
  if (degenerate || g.to_canvas.det() == 0) {
    solid = g.stops.back().color;
    return GradientOutcome::Solid;
  }
  out = std::move(g);
  return GradientOutcome::Gradient;
}

}  // namespace aniclipart::svg::detail
