#include "aniclipart/vector_anim/lottie.h"

#include <zip.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "aniclipart/core/atomic_file.h"
#include "aniclipart/imageio/png.h"
#include "aniclipart/core/error.h"
#include "frame_values.h"

namespace aniclipart::vector_anim {

namespace {

// Insertion-ordered: rlottie's streaming parser needs "ty" before the other members.
using json = nlohmann::ordered_json;
using detail::round_to;

json static_value(json k) { return json{{"a", 0}, {"k", std::move(k)}}; }

// An animatable property from one value per frame: static when every frame has the same value,
// else one keyframe per frame (hold, or linear back into frame 0 at t = F).
json animated(const std::vector<json>& per_frame, Interpolation mode, bool wrap_in_array) {
  bool same = true;
  for (const json& v : per_frame)
    if (v != per_frame[0]) same = false;
  if (same) return static_value(per_frame[0]);
  json keys = json::array();
  const size_t n = per_frame.size();
  for (size_t f = 0; f <= n; ++f) {
    if (f == n && mode == Interpolation::Hold) break;
    json k;
    k["t"] = static_cast<double>(f);
    k["s"] = wrap_in_array ? json::array({per_frame[f % n]}) : per_frame[f % n];
    if (f < n) {
      if (mode == Interpolation::Hold) {
        k["h"] = 1;
      } else {
        k["o"] = json{{"x", 0}, {"y", 0}};
        k["i"] = json{{"x", 1}, {"y", 1}};
      }
    }
    keys.push_back(std::move(k));
  }
  return json{{"a", 1}, {"k", std::move(keys)}};
}

json point(svg::Vec2 p, int decimals) { return json::array({round_to(p.x, decimals), round_to(p.y, decimals)}); }

json color(const svg::Rgba& c) {
  return json::array({round_to(c.r, 4), round_to(c.g, 4), round_to(c.b, 4), 1});
}

// A closed contour whose last point equals its first in every frame is written without the
// duplicate vertex (the closing segment's tangents go to vertex 0); the choice must be the same
// in every frame so that every keyframe has the same vertex count.
bool drops_last_vertex(const VectorAnimation& a, size_t path, size_t contour) {
  for (const svg::Scene& s : a.frames) {
    const svg::Contour& c = s.paths[path].contours[contour];
    if (!c.closed || c.points.size() < 4 || c.points.front() != c.points.back()) return false;
  }
  return true;
}

// Lottie bezier {c, v, i, o} of a 1 + 3n point contour, tangents relative to their vertex.
json bezier(const svg::Contour& c, bool drop_last, int decimals) {
  const size_t segs = c.segment_count();
  const size_t nv = drop_last ? segs : segs + 1;
  json v = json::array(), in = json::array(), out = json::array();
  const auto rel = [&](svg::Vec2 p, svg::Vec2 origin) {
    // Round both before subtracting, so vertex + tangent is the rounded control point.
    return json::array({round_to(round_to(p.x, decimals) - round_to(origin.x, decimals), decimals),
                        round_to(round_to(p.y, decimals) - round_to(origin.y, decimals), decimals)});
  };
  for (size_t k = 0; k < nv; ++k) {
    const svg::Vec2 p = c.points[3 * k];
    v.push_back(point(p, decimals));
    // In tangent: the second control point of the segment ending here.
    if (k > 0) {
      in.push_back(rel(c.points[3 * k - 1], p));
    } else if (drop_last) {
      in.push_back(rel(c.points[3 * segs - 1], p));
    } else {
      in.push_back(json::array({0, 0}));
    }
    // Out tangent: the first control point of the segment starting here.
    if (k < segs) {
      out.push_back(rel(c.points[3 * k + 1], p));
    } else {
      out.push_back(json::array({0, 0}));
    }
  }
  return json{{"c", c.closed}, {"v", std::move(v)}, {"i", std::move(in)}, {"o", std::move(out)}};
}

json group_transform() {
  return json{{"ty", "tr"},
              {"a", static_value(json::array({0, 0}))},
              {"p", static_value(json::array({0, 0}))},
              {"s", static_value(json::array({100, 100}))},
              {"r", static_value(0)},
              {"o", static_value(100)},
              {"sk", static_value(0)},
              {"sa", static_value(0)}};
}

// Lottie's flat stop list: [offset, r, g, b]… then [offset, alpha]… when any stop is translucent.
json gradient_stops(const svg::Gradient& g) {
  json k = json::array();
  bool alpha = false;
  for (const svg::GradientStop& s : g.stops) {
    k.push_back(round_to(std::clamp(s.offset, 0.0, 1.0), 4));
    k.push_back(round_to(s.color.r, 4));
    k.push_back(round_to(s.color.g, 4));
    k.push_back(round_to(s.color.b, 4));
    if (s.color.a < 1) alpha = true;
  }
  if (alpha)
    for (const svg::GradientStop& s : g.stops) {
      k.push_back(round_to(std::clamp(s.offset, 0.0, 1.0), 4));
      k.push_back(round_to(s.color.a, 4));
    }
  return json{{"p", g.stops.size()}, {"k", static_value(std::move(k))}};
}

struct GradientGeometry {
  svg::Vec2 s, e;
  double highlight = 0;  // percent of |e - s|
};

GradientGeometry geometry(const svg::Gradient& g) {
  const svg::Affine& m = g.to_canvas;
  GradientGeometry out;
  if (g.type == svg::Gradient::Type::Linear) {
    // Lottie's t(q) = (q - s)·(e - s)/|e - s|² must equal SVG's projection in gradient space,
    // t(q) = (M⁻¹q - p0)·d/|d|² = (q - s)·L⁻ᵀd/|d|² with s = M p0: so e - s = g/|g|², g = L⁻ᵀd/|d|².
    const svg::Vec2 d = g.p1 - g.p0;
    const double dd = dot(d, d), det = m.det();
    out.s = m.apply(g.p0);
    if (!(dd > 0) || !(std::abs(det) > 0)) {
      out.e = out.s + svg::Vec2{1e-3, 0};
      return out;
    }
    const svg::Vec2 gv{(m.d * d.x - m.b * d.y) / det / dd, (-m.c * d.x + m.a * d.y) / det / dd};
    out.e = out.s + (1.0 / dot(gv, gv)) * gv;
    return out;
  }
  // Radial: Lottie's gradient is a circle; an affine maps SVG's circle to an ellipse, so use the
  // circle of the same area (exact for similarities), the focal point as the highlight.
  const double scale = std::sqrt(std::abs(m.det()));
  const double r = std::max(g.radius * scale, 1e-6);
  out.s = m.apply(g.center);
  const svg::Vec2 fo = m.apply(g.focal) - out.s;
  const double fl = length(fo);
  svg::Vec2 u = fl > 1e-9 ? (1.0 / fl) * fo : svg::Vec2{m.a, m.b};
  const double ul = length(u);
  u = ul > 0 ? (1.0 / ul) * u : svg::Vec2{1, 0};
  out.e = out.s + r * u;
  out.highlight = std::min(fl / r, 0.99) * 100;
  return out;
}

json paint_style(const VectorAnimation& a, size_t i, bool stroke, const LottieOptions& o) {
  const svg::Path& p0 = a.frames[0].paths[i];
  const svg::Paint& paint = stroke ? p0.stroke : p0.fill;
  json st;
  const bool grad = paint.kind == svg::Paint::Kind::Gradient;
  st["ty"] = grad ? (stroke ? "gs" : "gf") : (stroke ? "st" : "fl");
  st["nm"] = stroke ? "stroke" : "fill";
  double opacity = paint.opacity;
  if (grad) {
    const svg::Gradient& g0 = paint.gradient;
    st["t"] = g0.type == svg::Gradient::Type::Linear ? 1 : 2;
    st["g"] = gradient_stops(g0);
    std::vector<json> s, e, h;
    for (const svg::Scene& f : a.frames) {
      const svg::Paint& pf = stroke ? f.paths[i].stroke : f.paths[i].fill;
      const GradientGeometry gg = geometry(pf.gradient);
      s.push_back(point(gg.s, o.decimals < 0 ? -1 : o.decimals + 1));
      e.push_back(point(gg.e, o.decimals < 0 ? -1 : o.decimals + 1));
      h.push_back(round_to(gg.highlight, 3));
    }
    st["s"] = animated(s, o.interpolation, false);
    st["e"] = animated(e, o.interpolation, false);
    if (g0.type == svg::Gradient::Type::Radial) {
      st["h"] = animated(h, o.interpolation, false);
      st["a"] = static_value(0);
    }
  } else {
    st["c"] = static_value(color(paint.color));
    opacity *= paint.color.a;
  }
  st["o"] = static_value(round_to(opacity * 100, 3));
  if (stroke) {
    const svg::StrokeStyle& ss = p0.stroke_style;
    st["w"] = static_value(round_to(ss.width, 4));
    st["lc"] = ss.cap == svg::LineCap::Butt ? 1 : ss.cap == svg::LineCap::Round ? 2 : 3;
    st["lj"] = ss.join == svg::LineJoin::Miter ? 1 : ss.join == svg::LineJoin::Round ? 2 : 3;
    st["ml"] = ss.miter_limit;
    if (!ss.dashes.empty()) {
      std::vector<double> dashes = ss.dashes;
      if (dashes.size() % 2) dashes.insert(dashes.end(), ss.dashes.begin(), ss.dashes.end());
      json d = json::array();
      for (size_t k = 0; k < dashes.size(); ++k)
        d.push_back(json{{"n", k % 2 ? "g" : "d"}, {"nm", k % 2 ? "gap" : "dash"},
                         {"v", static_value(round_to(dashes[k], 4))}});
      d.push_back(json{{"n", "o"}, {"nm", "offset"}, {"v", static_value(round_to(ss.dash_offset, 4))}});
      st["d"] = std::move(d);
    }
  } else {
    st["r"] = p0.fill_rule == svg::FillRule::NonZero ? 1 : 2;
  }
  return st;
}

// The opacity groups enclosing `p`, outermost first.
std::vector<int> group_chain(const svg::Scene& s, const svg::Path& p) {
  std::vector<int> chain;
  for (int g = p.opacity_group; g >= 0 && g < static_cast<int>(s.opacity_groups.size()) && chain.size() < 10000;
       g = s.opacity_groups[static_cast<size_t>(g)].parent)
    chain.insert(chain.begin(), g);
  return chain;
}

json layer_transform(double sx, double sy, double opacity) {
  return json{{"a", static_value(json::array({0, 0, 0}))},
              {"p", static_value(json::array({0, 0, 0}))},
              {"s", static_value(json::array({round_to(sx * 100, 6), round_to(sy * 100, 6), 100}))},
              {"r", static_value(0)},
              {"o", static_value(round_to(opacity * 100, 3))}};
}

std::string hex_color(const svg::Rgba& c) {
  static const char* hex = "0123456789abcdef";
  std::string s = "#";
  for (float ch : {c.r, c.g, c.b}) {
    const int v = static_cast<int>(std::lround(std::clamp(static_cast<double>(ch), 0.0, 1.0) * 255));
    s += hex[v >> 4];
    s += hex[v & 15];
  }
  return s;
}

// Builds the layer lists: one shape layer per path; the paths of an opacity group go into a
// precomposition whose layer carries the group's opacity (composited as one, as SVG does).
struct LayerBuilder {
  const VectorAnimation& a;
  const LottieOptions& o;
  double sx, sy;
  int w, h;
  double frames;
  std::vector<std::vector<int>> chains;  // per path: its opacity groups, outermost first
  json assets;

  // The shape layer of path n with its stroke and/or fill.
  json path_layer(size_t n, double opacity, bool with_stroke = true, bool with_fill = true) const {
    const svg::Path& p0 = a.frames[0].paths[n];
    json items = json::array();
    for (size_t c = 0; c < p0.contours.size(); ++c) {
      if (p0.contours[c].points.empty()) continue;
      const bool drop = drops_last_vertex(a, n, c);
      std::vector<json> per_frame;
      per_frame.reserve(a.frames.size());
      for (const svg::Scene& s : a.frames) per_frame.push_back(bezier(s.paths[n].contours[c], drop, o.decimals));
      items.push_back(json{{"ty", "sh"}, {"nm", "contour " + std::to_string(c)},
                           {"ks", animated(per_frame, o.interpolation, true)}});
    }
    // Within a group, earlier items are drawn on top: the stroke before the fill.
    if (with_stroke && p0.stroke.visible()) items.push_back(paint_style(a, n, true, o));
    if (with_fill && p0.fill.visible()) items.push_back(paint_style(a, n, false, o));
    items.push_back(group_transform());
    const std::string name = p0.id.empty() ? "path " + std::to_string(n) : p0.id;
    json group{{"ty", "gr"}, {"nm", name}, {"np", items.size()}, {"it", std::move(items)}};
    return json{{"ty", 4}, {"ddd", 0}, {"ind", 0}, {"nm", name}, {"sr", 1},
                {"ks", layer_transform(sx, sy, opacity)},
                {"ao", 0}, {"ip", 0}, {"op", frames}, {"st", 0}, {"bm", 0},
                {"shapes", json::array({std::move(group)})}};
  }

  // A picture path (svg::Paint::Kind::Image fill): an image layer (ty 2) showing the picture as an
  // embedded PNG asset, under a null layer (ty 3) it is parented to. Each frame's picture →
  // composition map M = T · R(φ) · diag(σ1, σ2) · R(θ) (the 2 × 2 SVD in closed form; σ2 < 0 for
  // a reflection): the null layer carries T · R(φ) · diag(σ1, σ2), the image layer R(θ) — no
  // skew property is needed (players differ on it). The layer shows the whole picture: the outline
  // of a slice-clipped or deformed rectangle is not applied. Returns {image layer, null layer}
  // (bottom first); `layers` links the parent once the indices are known.
  std::vector<json> picture_layers(size_t n, double opacity) {
    const svg::ImagePaint& im = a.frames[0].paths[n].fill.image;
    const std::string id = "picture_" + std::to_string(assets.size());
    const svg::Picture& pic = *im.picture;
    assets.push_back(json{{"id", id}, {"w", pic.width}, {"h", pic.height}, {"u", ""},
                          {"p", imageio::png_data_uri(imageio::ImageRgba8{pic.width, pic.height, pic.rgba})},
                          {"e", 1}});
    std::vector<json> pos, outer_rot, scale, inner_rot;
    double prev_phi = 0, prev_theta = 0;
    for (size_t f = 0; f < a.frames.size(); ++f) {
      const svg::Affine m = svg::Affine::scale(sx, sy) * a.frames[f].paths[n].fill.image.to_canvas;
      const double e = (m.a + m.d) / 2, ff = (m.a - m.d) / 2, g = (m.b + m.c) / 2, h = (m.b - m.c) / 2;
      const double q = std::hypot(e, h), r = std::hypot(ff, g);
      const double a1 = std::atan2(g, ff), a2 = std::atan2(h, e);
      double theta = (a2 - a1) / 2 * 180 / M_PI, phi = (a2 + a1) / 2 * 180 / M_PI;
      if (f > 0) {
        while (theta - prev_theta > 180) theta -= 360;
        while (theta - prev_theta < -180) theta += 360;
        while (phi - prev_phi > 180) phi -= 360;
        while (phi - prev_phi < -180) phi += 360;
      }
      prev_theta = theta, prev_phi = phi;
      pos.push_back(json::array({round_to(m.e, 4), round_to(m.f, 4), 0}));
      outer_rot.push_back(round_to(phi, 4));
      inner_rot.push_back(round_to(theta, 4));
      scale.push_back(json::array({round_to((q + r) * 100, 4), round_to((q - r) * 100, 4), 100}));
    }
    const std::string name = im.id.empty() ? "picture " + std::to_string(n) : im.id;
    const json null_ks{{"a", static_value(json::array({0, 0, 0}))},
                       {"p", animated(pos, o.interpolation, false)},
                       {"r", animated(outer_rot, o.interpolation, false)},
                       {"s", animated(scale, o.interpolation, false)},
                       {"o", static_value(100)}};
    const json image_ks{{"a", static_value(json::array({0, 0, 0}))},
                        {"p", static_value(json::array({0, 0, 0}))},
                        {"r", animated(inner_rot, o.interpolation, false)},
                        {"s", static_value(json::array({100, 100, 100}))},
                        {"o", static_value(round_to(opacity * 100, 3))}};
    json image{{"ty", 2}, {"ddd", 0}, {"ind", 0}, {"nm", name}, {"refId", id}, {"sr", 1}, {"ks", image_ks},
               {"ao", 0}, {"ip", 0}, {"op", frames}, {"st", 0}, {"bm", 0}, {"_picture_parent", true}};
    json null_layer{{"ty", 3}, {"ddd", 0}, {"ind", 0}, {"nm", name + " (placement)"}, {"sr", 1}, {"ks", null_ks},
                    {"ao", 0}, {"ip", 0}, {"op", frames}, {"st", 0}, {"bm", 0}};
    return {std::move(image), std::move(null_layer)};
  }

  // A precomposition asset holding `inner` (top first), and the layer that shows it faded.
  json precomp(json inner, const std::string& name_hint, double opacity) {
    const std::string id = "opacity_group_" + std::to_string(assets.size());
    const std::string name = name_hint.empty() ? id : name_hint;
    assets.push_back(json{{"id", id}, {"nm", name}, {"layers", std::move(inner)}});
    return json{{"ty", 0}, {"ddd", 0}, {"ind", 0}, {"nm", name}, {"refId", id}, {"sr", 1},
                {"ks", layer_transform(1, 1, opacity)},
                {"ao", 0}, {"w", w}, {"h", h}, {"ip", 0}, {"op", frames}, {"st", 0}, {"bm", 0}};
  }

  // The layers (bottom first) of group g, whose paths are [i, j) at chain depth `depth`: one
  // precomposition, or, when g has a mask group (its paths come last), the precomposition of the
  // other paths with a track matte ("tt": alpha 1, luma 3) under the mask's precomposition ("td").
  std::vector<json> group_layers(int g, size_t i, size_t j, size_t depth) {
    const auto& groups = a.frames[0].opacity_groups;
    const svg::OpacityGroup& og = groups[static_cast<size_t>(g)];
    size_t k = i;  // first path of the mask group, if any
    while (k < j && !(chains[k].size() > depth + 1 &&
                      groups[static_cast<size_t>(chains[k][depth + 1])].role != svg::OpacityGroup::Role::Content))
      ++k;
    if (k == j) return {precomp(layers(i, j, depth + 1), og.id, og.opacity)};
    const int m = chains[k][depth + 1];
    const svg::OpacityGroup& mg = groups[static_cast<size_t>(m)];
    json content = precomp(layers(i, k, depth + 1), og.id, og.opacity);
    content["tt"] = mg.role == svg::OpacityGroup::Role::MaskAlpha ? 1 : 3;
    std::vector<json> matte = group_layers_of_mask(m, k, j, depth + 1);
    std::vector<json> out{std::move(content)};
    for (json& l : matte) out.push_back(std::move(l));
    return out;
  }

  // The mask group m's layers (paths [i, j) at depth `depth`): its own content (with its own
  // mask, if any) as one precomposition marked as the matte of the layer below it.
  std::vector<json> group_layers_of_mask(int m, size_t i, size_t j, size_t depth) {
    std::vector<json> inner = group_layers(m, i, j, depth);
    // A matte is one layer: when m has a mask of its own, precompose the pair first.
    json matte;
    if (inner.size() == 1) {
      matte = std::move(inner[0]);
    } else {
      json top_first = json::array();
      int ind = 1;
      for (size_t q = inner.size(); q-- > 0;) {
        inner[q]["ind"] = ind++;
        top_first.push_back(std::move(inner[q]));
      }
      matte = precomp(std::move(top_first), "", 1);
    }
    matte["td"] = 1;
    return {std::move(matte)};
  }

  // Layers, top first, for paths [begin, end) that share their first `depth` opacity groups.
  json layers(size_t begin, size_t end, size_t depth) {
    std::vector<json> bottom_up;
    for (size_t i = begin; i < end;) {
      if (chains[i].size() <= depth) {
        const svg::Path& p = a.frames[0].paths[i];
        if (p.fill.kind == svg::Paint::Kind::Image && p.fill.image.picture && p.fill.image.picture->width > 0) {
          for (json& l : picture_layers(i, p.opacity * p.fill.opacity)) bottom_up.push_back(std::move(l));
          if (p.stroke.visible()) bottom_up.push_back(path_layer(i, p.opacity, true, false));
        } else if (p.opacity < 1 && p.fill.visible() && p.stroke.visible()) {
          // A shape layer's opacity fades the fill and the stroke one by one (the fill would show
          // through the stroke); SVG fades the element as one: a precomposition does that. Its
          // stroke and fill are two layers in it, as rlottie composites only a precomposition of
          // several layers off-screen (with one, it passes the opacity down to each paint).
          bottom_up.push_back(
              precomp(json::array({path_layer(i, 1, true, false), path_layer(i, 1, false, true)}), p.id, p.opacity));
        } else {
          bottom_up.push_back(path_layer(i, p.opacity));
        }
        ++i;
        continue;
      }
      const int g = chains[i][depth];
      size_t j = i;
      while (j < end && chains[j].size() > depth && chains[j][depth] == g) ++j;
      for (json& l : group_layers(g, i, j, depth)) bottom_up.push_back(std::move(l));
      i = j;
    }
    json out = json::array();
    int ind = 1;
    for (size_t k = bottom_up.size(); k-- > 0;) {
      bottom_up[k]["ind"] = ind++;
      out.push_back(std::move(bottom_up[k]));
    }
    // A picture's image layer follows its null layer (listed just before it, top first).
    for (size_t k = 1; k < out.size(); ++k)
      if (out[k].contains("_picture_parent")) {
        out[k].erase("_picture_parent");
        out[k]["parent"] = out[k - 1]["ind"];
      }
    return out;
  }
};

}  // namespace

std::string lottie_json(const VectorAnimation& a, const LottieOptions& o) {
  validate_animation(a);
  const svg::Scene& s0 = a.frames[0];
  const int w = o.width > 0 ? o.width : std::max(1, static_cast<int>(std::lround(s0.width)));
  const int h = o.height > 0 ? o.height : std::max(1, static_cast<int>(std::lround(s0.height)));
  const double sx = w / s0.width, sy = h / s0.height;
  const double frames = static_cast<double>(a.frames.size());
  json root;
  root["v"] = "5.7.0";
  root["ver"] = 10000;
  root["nm"] = o.name;
  root["fr"] = a.fps;
  root["ip"] = 0;
  root["op"] = frames;
  root["w"] = w;
  root["h"] = h;
  root["ddd"] = 0;
  LayerBuilder builder{a, o, sx, sy, w, h, frames, {}, json::array()};
  for (const svg::Path& p : s0.paths) builder.chains.push_back(group_chain(s0, p));
  json layers = builder.layers(0, s0.paths.size(), 0);
  int ind = static_cast<int>(layers.size()) + 1;
  if (a.background) {
    layers.push_back(json{{"ty", 1}, {"ddd", 0}, {"ind", ind++}, {"nm", "background"}, {"sr", 1},
                          {"ks", layer_transform(1, 1, a.background->a)},
                          {"ao", 0}, {"sw", w}, {"sh", h}, {"sc", hex_color(*a.background)},
                          {"ip", 0}, {"op", frames}, {"st", 0}, {"bm", 0}});
  }
  root["assets"] = std::move(builder.assets);
  root["layers"] = std::move(layers);
  return root.dump();
}

void write_lottie(const std::string& path, const VectorAnimation& a, const LottieOptions& o) {
  core::write_file_atomic(path, lottie_json(a, o));
}

void write_dotlottie(const std::string& path, const VectorAnimation& a, const LottieOptions& o, const std::string& id) {
  if (id.empty() || id.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-") !=
                        std::string::npos)
    throw usage_error("dotLottie: animation id \"" + id + "\" must be letters, digits, '_' or '-'");
  const std::string animation = lottie_json(a, o);
  const json manifest{{"version", "1"},
                      {"generator", "aniclipart"},
                      {"author", "aniclipart"},
                      {"activeAnimationId", id},
                      {"animations", json::array({json{{"id", id},
                                                       {"loop", true},
                                                       {"autoplay", true},
                                                       {"speed", 1},
                                                       {"direction", 1},
                                                       {"playMode", "normal"}}})}};
  const std::string manifest_text = manifest.dump(2);
  core::write_via_temp(path, [&](const std::string& tmp) {
    int err = 0;
    zip_t* z = zip_open(tmp.c_str(), ZIP_CREATE | ZIP_TRUNCATE, &err);
    if (!z) {
      zip_error_t ze;
      zip_error_init_with_code(&ze, err);
      const std::string why = zip_error_strerror(&ze);
      zip_error_fini(&ze);
      throw input_error(path, "cannot write output: " + why);
    }
    const auto add = [&](const std::string& name, const std::string& bytes) {
      zip_source_t* src = zip_source_buffer(z, bytes.data(), bytes.size(), 0);
      if (!src || zip_file_add(z, name.c_str(), src, ZIP_FL_OVERWRITE | ZIP_FL_ENC_UTF_8) < 0) {
        if (src) zip_source_free(src);
        const std::string why = zip_strerror(z);
        zip_discard(z);
        throw input_error(path, "cannot write output: " + why);
      }
    };
    add("manifest.json", manifest_text);
    add("animations/" + id + ".json", animation);
    if (zip_close(z) != 0) {
      const std::string why = zip_strerror(z);
      zip_discard(z);
      throw input_error(path, "cannot write output: " + why);
    }
  });
}

}  // namespace aniclipart::vector_anim
