// raster::make_layout and the plain-array views of a scene's points and layer colours (no LibTorch).
#include "aniclipart/raster/layout.h"

#include <cmath>

#include "aniclipart/core/error.h"

namespace aniclipart::raster {

RenderOptions fit_options(const svg::Scene& scene, int width, int height) {
  RenderOptions o;
  o.width = width;
  o.height = height;
  const double sx = scene.width > 0 ? width / scene.width : 1, sy = scene.height > 0 ? height / scene.height : 1;
  o.view = svg::Affine::scale(sx, sy);
  return o;
}

RasterLayout make_layout(const svg::Scene& scene, const RenderOptions& o) {
  ANICLIPART_CHECK(o.width > 0 && o.height > 0 && o.width <= 16384 && o.height <= 16384,
                   "output size must be in 1..16384 per side, got ", o.width, "x", o.height);
  ANICLIPART_CHECK(o.tolerance > 0, "tolerance must be positive");
  RasterLayout L;
  L.width = o.width;
  L.height = o.height;
  L.tolerance = o.tolerance;
  L.background = o.background;
  for (const auto& g : scene.opacity_groups) L.groups.push_back({g.opacity, g.parent, g.role, false});
  const int ng = static_cast<int>(L.groups.size());
  for (int i = 0; i < ng; ++i) {  // parent links in range and acyclic
    int steps = 0;
    for (int g = i; g >= 0; g = L.groups[g].parent) {
      ANICLIPART_CHECK(g < ng && ++steps <= ng, "opacity group ", i, " has an invalid or cyclic parent chain");
    }
  }
  for (const auto& g : scene.opacity_groups)
    if (g.role != svg::OpacityGroup::Role::Content) {
      ANICLIPART_CHECK(g.parent >= 0 && !L.groups[g.parent].has_mask,
                       "a mask group needs a parent group with no other mask (group \"", g.id, "\")");
      L.groups[g.parent].has_mask = true;
    }
  const double scale = std::sqrt(std::fabs(o.view.det()));
  int64_t next = 0;
  for (size_t pi = 0; pi < scene.paths.size(); ++pi) {
    const svg::Path& p = scene.paths[pi];
    std::vector<ContourSpan> spans;
    for (const auto& c : p.contours) {
      spans.push_back({next, static_cast<int64_t>(c.points.size()), c.closed});
      next += static_cast<int64_t>(c.points.size());
    }
    L.paths.push_back(std::move(spans));
    const bool fill = p.fill.visible() && !p.contours.empty();
    const bool stroke = p.stroke.visible() && p.stroke_style.width > 0 && !p.contours.empty();
    int group = p.opacity_group;
    if (fill && stroke && p.opacity < 1) {
      L.groups.push_back({p.opacity, group, svg::OpacityGroup::Role::Content, false});
      group = static_cast<int>(L.groups.size()) - 1;
    }
    auto add = [&](bool is_stroke) {
      LayerSpec s;
      s.path = static_cast<int>(pi);
      s.stroke = is_stroke;
      s.group = group;
      s.fill_rule = p.fill_rule;
      const svg::Paint& paint = is_stroke ? p.stroke : p.fill;
      s.paint = paint;
      s.gradient = paint.kind == svg::Paint::Kind::Gradient || paint.kind == svg::Paint::Kind::Image;
      if (paint.kind == svg::Paint::Kind::Gradient) s.paint.gradient.to_canvas = o.view * paint.gradient.to_canvas;
      if (paint.kind == svg::Paint::Kind::Image) s.paint.image.to_canvas = o.view * paint.image.to_canvas;
      if (is_stroke) {
        s.stroke_style = p.stroke_style;
        s.stroke_style.width *= scale;
        for (double& d : s.stroke_style.dashes) d *= scale;
        s.stroke_style.dash_offset *= scale;
      }
      L.layers.push_back(std::move(s));
    };
    if (fill) add(false);
    if (stroke) add(true);
  }
  L.point_count = next;
  return L;
}

template <typename T>
std::vector<T> scene_point_values(const svg::Scene& scene, const svg::Affine& view) {
  size_t n = 0;
  for (const auto& p : scene.paths) n += p.point_count();
  std::vector<T> out;
  out.reserve(2 * n);
  for (const auto& p : scene.paths)
    for (const auto& c : p.contours)
      for (const auto& v : c.points) {
        const svg::Vec2 q = view.apply(v);
        out.push_back(static_cast<T>(q.x));
        out.push_back(static_cast<T>(q.y));
      }
  return out;
}

template <typename T>
std::vector<T> layer_color_values(const svg::Scene& scene, const RasterLayout& layout) {
  std::vector<T> out;
  out.reserve(4 * layout.layers.size());
  for (const auto& l : layout.layers) {
    const svg::Path& p = scene.paths[l.path];
    const svg::Paint& paint = l.stroke ? p.stroke : p.fill;
    // Element opacity is folded in unless the element became its own opacity group.
    const bool own_group = p.fill.visible() && p.stroke.visible() && p.stroke_style.width > 0 && p.opacity < 1;
    const double op = paint.opacity * (own_group ? 1.0 : p.opacity);
    if (l.gradient) {
      for (double v : {1.0, 1.0, 1.0, op}) out.push_back(static_cast<T>(v));
    } else {
      for (double v : {static_cast<double>(paint.color.r), static_cast<double>(paint.color.g),
                       static_cast<double>(paint.color.b), paint.color.a * op})
        out.push_back(static_cast<T>(v));
    }
  }
  return out;
}

template std::vector<float> scene_point_values<float>(const svg::Scene&, const svg::Affine&);
template std::vector<double> scene_point_values<double>(const svg::Scene&, const svg::Affine&);
template std::vector<float> layer_color_values<float>(const svg::Scene&, const RasterLayout&);
template std::vector<double> layer_color_values<double>(const svg::Scene&, const RasterLayout&);

}  // namespace aniclipart::raster
