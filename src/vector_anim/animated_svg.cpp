#include "aniclipart/vector_anim/animated_svg.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <string>
#include <system_error>
#include <vector>

#include "aniclipart/core/atomic_file.h"
#include "aniclipart/core/error.h"
#include "aniclipart/svg/scene_groups.h"
#include "aniclipart/svg/write_svg.h"
#include "frame_values.h"

namespace aniclipart::vector_anim {

namespace {

using detail::num;

std::string background_rect(const svg::Scene& s, const std::optional<svg::Rgba>& bg) {
  if (!bg) return {};
  const svg::Rgba& c = *bg;
  return "<rect aniclipart:role=\"background\" x=\"0\" y=\"0\" width=\"" + num(s.width) + "\" height=\"" +
         num(s.height) + "\" fill=\"rgb(" + num(static_cast<double>(c.r) * 100) + "%," +
         num(static_cast<double>(c.g) * 100) + "%," + num(static_cast<double>(c.b) * 100) + "%)\" fill-opacity=\"" +
         num(static_cast<double>(c.a)) + "\"/>\n";
}

// Timing attributes shared by every animation element.
struct Timing {
  std::string key_times, tail;  // tail: dur, repeatCount, calcMode
};

Timing timing(size_t frames, double fps, Interpolation mode) {
  Timing t;
  const size_t n = mode == Interpolation::Hold ? frames : frames + 1;
  for (size_t k = 0; k < n; ++k) {
    if (k) t.key_times += ';';
    t.key_times += k + 1 == n && mode == Interpolation::Linear ? "1" : num(static_cast<double>(k) / frames);
  }
  t.tail = " dur=\"" + num(static_cast<double>(frames) / fps) + "s\" repeatCount=\"indefinite\" calcMode=\"" +
           (mode == Interpolation::Hold ? "discrete" : "linear") + "\"";
  return t;
}

// values="v0;v1;…" from one text per frame (Linear: frame 0 again at the end).
std::string values_text(const std::vector<std::string>& per_frame, Interpolation mode) {
  std::string o;
  for (size_t f = 0; f < per_frame.size(); ++f) {
    if (f) o += ';';
    o += per_frame[f];
  }
  if (mode == Interpolation::Linear) o += ";" + per_frame[0];
  return o;
}

bool all_equal(const std::vector<std::string>& v) {
  for (const std::string& s : v)
    if (s != v[0]) return false;
  return true;
}

const svg::Gradient& gradient_of(const svg::Path& p, bool stroke) { return stroke ? p.stroke.gradient : p.fill.gradient; }

// The <animate>/<animateTransform> children of the gradient of path i's fill or stroke; "" when
// its geometry is the same in every frame.
std::string transform_animation(const VectorAnimation& a, size_t i, bool stroke, const Timing& tm, Interpolation mode,
                                const char* attribute, const std::function<const svg::Affine&(const svg::Paint&)>& get);

std::string gradient_animation(const VectorAnimation& a, size_t i, bool stroke, const Timing& tm, Interpolation mode) {
  const svg::Paint& p0 = stroke ? a.frames[0].paths[i].stroke : a.frames[0].paths[i].fill;
  if (p0.kind == svg::Paint::Kind::Image)
    return transform_animation(a, i, stroke, tm, mode, "patternTransform",
                               [](const svg::Paint& p) -> const svg::Affine& { return p.image.to_canvas; });
  if (p0.kind != svg::Paint::Kind::Gradient) return {};
  const bool lin = p0.gradient.type == svg::Gradient::Type::Linear;
  using Getter = std::function<double(const svg::Gradient&)>;
  std::vector<std::pair<const char*, Getter>> attrs;
  if (lin) {
    attrs = {{"x1", [](const svg::Gradient& g) { return g.p0.x; }},
             {"y1", [](const svg::Gradient& g) { return g.p0.y; }},
             {"x2", [](const svg::Gradient& g) { return g.p1.x; }},
             {"y2", [](const svg::Gradient& g) { return g.p1.y; }}};
  } else {
    attrs = {{"cx", [](const svg::Gradient& g) { return g.center.x; }},
             {"cy", [](const svg::Gradient& g) { return g.center.y; }},
             {"r", [](const svg::Gradient& g) { return g.radius; }},
             {"fx", [](const svg::Gradient& g) { return g.focal.x; }},
             {"fy", [](const svg::Gradient& g) { return g.focal.y; }},
             {"fr", [](const svg::Gradient& g) { return g.focal_radius; }}};
  }
  std::string o;
  for (const auto& [name, get] : attrs) {
    std::vector<std::string> v;
    for (const svg::Scene& s : a.frames) v.push_back(num(get(gradient_of(s.paths[i], stroke))));
    if (all_equal(v)) continue;
    o += std::string("  <animate attributeName=\"") + name + "\" values=\"" + values_text(v, mode) + "\" keyTimes=\"" +
         tm.key_times + "\"" + tm.tail + "/>\n";
  }
  return o + transform_animation(a, i, stroke, tm, mode, "gradientTransform",
                                 [](const svg::Paint& p) -> const svg::Affine& { return p.gradient.to_canvas; });
}

// The <animateTransform>s of a paint server's transform attribute (gradientTransform,
// patternTransform) over the frames; "" when it is the same in every frame.
std::string transform_animation(const VectorAnimation& a, size_t i, bool stroke, const Timing& tm, Interpolation mode,
                                const char* attribute, const std::function<const svg::Affine&(const svg::Paint&)>& get) {
  auto paint_of = [&](const svg::Scene& s) -> const svg::Paint& { return stroke ? s.paths[i].stroke : s.paths[i].fill; };
  std::string o;
  bool same = true;
  for (const svg::Scene& s : a.frames)
    if (!(get(paint_of(s)) == get(paint_of(a.frames[0])))) same = false;
  if (same) return o;
  std::vector<detail::AffineParts> parts;
  for (size_t f = 0; f < a.frames.size(); ++f) {
    const svg::Affine& m = get(paint_of(a.frames[f]));
    if (!(std::abs(m.det()) > 0) || !std::isfinite(m.det()))
      throw usage_error(str_cat("frame ", f, ", path ", i, ": singular ", stroke ? "stroke" : "fill", " ",
                                std::string(attribute) == "gradientTransform" ? "gradient" : "picture", " transform"));
    parts.push_back(detail::decompose(m));
  }
  // Unwrap the rotation so that linear interpolation turns the short way.
  for (size_t f = 1; f < parts.size(); ++f) {
    while (parts[f].angle_deg - parts[f - 1].angle_deg > 180) parts[f].angle_deg -= 360;
    while (parts[f].angle_deg - parts[f - 1].angle_deg < -180) parts[f].angle_deg += 360;
  }
  std::vector<std::string> tr, rot, skew, scale;
  for (const auto& q : parts) {
    tr.push_back(num(q.tx) + " " + num(q.ty));
    rot.push_back(num(q.angle_deg));
    skew.push_back(num(q.skew_deg));
    scale.push_back(num(q.sx) + " " + num(q.sy));
  }
  std::vector<std::string> rot_values = rot;
  std::string rot_text = values_text(rot_values, Interpolation::Hold);
  if (mode == Interpolation::Linear) {
    double back = parts[0].angle_deg;
    while (back - parts.back().angle_deg > 180) back -= 360;
    while (back - parts.back().angle_deg < -180) back += 360;
    rot_text += ";" + num(back);
  }
  const std::string head = std::string("  <animateTransform attributeName=\"") + attribute + "\" type=\"";
  const std::string keys = "\" keyTimes=\"" + tm.key_times + "\"" + tm.tail;
  // The first replaces the transform attribute; the others post-multiply (additive="sum").
  o += head + "translate\" values=\"" + values_text(tr, mode) + keys + "/>\n";
  o += head + "rotate\" values=\"" + rot_text + keys + " additive=\"sum\"/>\n";
  o += head + "skewX\" values=\"" + values_text(skew, mode) + keys + " additive=\"sum\"/>\n";
  o += head + "scale\" values=\"" + values_text(scale, mode) + keys + " additive=\"sum\"/>\n";
  return o;
}

}  // namespace

std::string animated_svg(const VectorAnimation& animation, const AnimatedSvgOptions& options) {
  validate_animation(animation);
  std::vector<svg::Scene> frames;
  frames.reserve(animation.frames.size());
  for (const svg::Scene& s : animation.frames) frames.push_back(detail::rounded_points(s, options.decimals));
  VectorAnimation a{std::move(frames), animation.fps, animation.background};
  const Timing tm = timing(a.frames.size(), a.fps, options.interpolation);
  svg::SvgWriteHooks hooks;
  hooks.id_prefix = options.id_prefix;
  hooks.body_prefix = background_rect(a.frames[0], a.background);
  hooks.path_children = [&](size_t i) -> std::string {
    std::vector<std::string> d;
    d.reserve(a.frames.size());
    for (const svg::Scene& s : a.frames) d.push_back(svg::path_data(s.paths[i].contours));
    if (d[0].empty()) return {};
    return "  <animate attributeName=\"d\" values=\"" + values_text(d, options.interpolation) + "\" keyTimes=\"" +
           tm.key_times + "\"" + tm.tail + "/>\n";
  };
  hooks.gradient_children = [&](size_t i, bool stroke) {
    return gradient_animation(a, i, stroke, tm, options.interpolation);
  };
  // A filter region is written once: make frame 0's cover the content of every frame.
  svg::Scene first = a.frames[0];
  for (size_t g = 0; g < first.opacity_groups.size(); ++g) {
    const int fi = first.opacity_groups[g].filter;
    if (fi < 0 || fi >= static_cast<int>(first.filters.size())) continue;
    double u[4] = {1e300, 1e300, -1e300, -1e300}, b0[4] = {0, 0, 0, 0};
    for (size_t f = 0; f < a.frames.size(); ++f) {
      double b[4];
      if (!svg::group_points_box(a.frames[f], static_cast<int>(g), b)) continue;
      if (f == 0) std::copy(b, b + 4, b0);
      u[0] = std::min(u[0], b[0]), u[1] = std::min(u[1], b[1]), u[2] = std::max(u[2], b[2]), u[3] = std::max(u[3], b[3]);
    }
    if (u[0] > u[2]) continue;
    svg::Filter& fl = first.filters[static_cast<size_t>(fi)];
    fl.grow_left += b0[0] - u[0], fl.grow_top += b0[1] - u[1], fl.grow_right += u[2] - b0[2], fl.grow_bottom += u[3] - b0[3];
  }
  return svg::write_svg(first, hooks);
}

void write_animated_svg(const std::string& path, const VectorAnimation& animation, const AnimatedSvgOptions& options) {
  core::write_file_atomic(path, animated_svg(animation, options));
}

std::vector<std::string> write_frame_svgs(const std::string& dir, const VectorAnimation& animation) {
  validate_animation(animation);
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw input_error(dir, "cannot create the directory: " + ec.message());
  std::vector<std::string> written;
  svg::SvgWriteHooks hooks;
  hooks.body_prefix = background_rect(animation.frames[0], animation.background);
  for (size_t f = 0; f < animation.frames.size(); ++f) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%04zu.svg", f);
    const std::string path = (std::filesystem::path(dir) / name).string();
    core::write_file_atomic(path, svg::write_svg(animation.frames[f], hooks));
    written.push_back(path);
  }
  return written;
}

}  // namespace aniclipart::vector_anim
