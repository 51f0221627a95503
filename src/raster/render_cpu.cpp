// CPU forward renderer: coverage masks per paint layer in parallel over layers, then compositing in
// parallel over rows, with a per-row stack of opacity-group buffers.
#include <ATen/ATen.h>
#include <ATen/Parallel.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "aniclipart/core/error.h"
#include "aniclipart/raster/render.h"
#include "coverage_kernel.h"
#include "flatten.h"
#include "paint_kernel.h"
#include "stroke_outline.h"

namespace aniclipart::raster {
namespace {

using svg::Vec2;

/// One thing to paint: a path's fill or its stroke.
struct Layer {
  const svg::Path* path = nullptr;
  bool stroke = false;
  int group = -1;  ///< innermost group (index into the render's group table), or -1
  float opacity = 1;
};

/// A coverage mask over the layer's clipped bounding box.
struct Mask {
  int x0 = 0, y0 = 0, w = 0, h = 0;
  std::vector<float> cov;  ///< h rows of (w + 1): coverage in [0, 1] after resolve
  PaintSampler paint;
};

struct Group {
  float opacity = 1;
  int parent = -1;
};

bool finite(Vec2 p) { return std::isfinite(p.x) && std::isfinite(p.y); }

// The edges of the layer's area, as closed polygons in output pixels.
std::vector<Polygon> layer_polygons(const Layer& layer, const RenderOptions& o) {
  std::vector<Polygon> polys;
  const svg::Path& p = *layer.path;
  for (const auto& c : p.contours) {
    Polyline line = flatten_contour(c, o.view, o.tolerance);
    if (!layer.stroke) {
      if (line.points.size() > 2) polys.push_back(std::move(line.points));
      continue;
    }
    svg::StrokeStyle style = p.stroke_style;
    const double scale = std::sqrt(std::fabs(o.view.det()));
    style.width *= scale;
    for (double& d : style.dashes) d *= scale;
    style.dash_offset *= scale;
    for (const Polyline& dash : dash_polyline(line, style)) stroke_polyline(dash, style, o.tolerance, polys);
  }
  return polys;
}

Mask build_mask(const Layer& layer, const RenderOptions& o) {
  Mask m;
  const std::vector<Polygon> polys = layer_polygons(layer, o);
  double minx = INFINITY, miny = INFINITY, maxx = -INFINITY, maxy = -INFINITY;
  for (const auto& poly : polys)
    for (const Vec2& v : poly) {
      if (!finite(v)) continue;
      minx = std::min(minx, v.x), maxx = std::max(maxx, v.x);
      miny = std::min(miny, v.y), maxy = std::max(maxy, v.y);
    }
  if (!(minx <= maxx) || maxx <= 0 || minx >= o.width || maxy <= 0 || miny >= o.height) return m;
  // Coverage left of the box is carried into column 0, so the box may start at the canvas' left edge.
  m.x0 = static_cast<int>(std::max(0.0, std::floor(minx)));
  m.y0 = static_cast<int>(std::max(0.0, std::floor(miny)));
  m.w = static_cast<int>(std::min<double>(o.width, std::ceil(maxx))) - m.x0;
  m.h = static_cast<int>(std::min<double>(o.height, std::ceil(maxy))) - m.y0;
  if (m.w <= 0 || m.h <= 0) return Mask{};
  m.cov.assign(static_cast<size_t>(m.h) * (m.w + 1), 0.0f);
  CoverageGrid<float> g{m.cov.data(), m.x0, m.y0, m.w, m.h};
  for (const auto& poly : polys) {
    const size_t n = poly.size();
    for (size_t i = 0; i < n; ++i) {
      const Vec2 a = poly[i], b = poly[(i + 1) % n];
      if (!finite(a) || !finite(b)) continue;
      accumulate_edge<float>(g, static_cast<float>(a.x), static_cast<float>(a.y), static_cast<float>(b.x),
                             static_cast<float>(b.y));
    }
  }
  const bool evenodd = !layer.stroke && layer.path->fill_rule == svg::FillRule::EvenOdd;
  for (int r = 0; r < m.h; ++r) resolve_row(m.cov.data() + static_cast<size_t>(r) * (m.w + 1), m.w, evenodd);
  svg::Paint paint = layer.stroke ? layer.path->stroke : layer.path->fill;
  paint.opacity *= layer.opacity;
  m.paint = make_paint_sampler(paint, o.view);
  return m;
}

// Per-row compositing state: the open groups and their row buffers (W·4 premultiplied floats).
struct RowState {
  std::vector<int> chain;                 // open group ids, outermost first
  std::vector<std::vector<float>> bufs;   // bufs[0] is the row itself, bufs[k] belongs to chain[k-1]
};

void pop_group(RowState& s, const std::vector<Group>& groups) {
  const float op = groups[s.chain.back()].opacity;
  std::vector<float>& child = s.bufs.back();
  std::vector<float>& parent = s.bufs[s.bufs.size() - 2];
  for (size_t i = 0; i < child.size(); i += 4) {
    const float a = child[i + 3] * op;
    if (a <= 0) continue;
    const float k = 1 - a;
    for (int c = 0; c < 4; ++c) parent[i + c] = child[i + c] * op + k * parent[i + c];
  }
  s.bufs.pop_back();
  s.chain.pop_back();
}

void enter_chain(RowState& s, const std::vector<int>& want, const std::vector<Group>& groups, int width) {
  size_t common = 0;
  while (common < s.chain.size() && common < want.size() && s.chain[common] == want[common]) ++common;
  while (s.chain.size() > common) pop_group(s, groups);
  for (size_t k = common; k < want.size(); ++k) {
    s.chain.push_back(want[k]);
    s.bufs.emplace_back(static_cast<size_t>(width) * 4, 0.0f);
  }
}

void composite_mask(const Mask& m, int y, float* row) {
  if (m.cov.empty() || y < m.y0 || y >= m.y0 + m.h) return;
  const float* cov = m.cov.data() + static_cast<size_t>(y - m.y0) * (m.w + 1);
  float c[4];
  for (int i = 0; i < m.w; ++i) {
    const float a = cov[i];
    if (a <= 0) continue;
    const int x = m.x0 + i;
    m.paint.sample(x + 0.5, y + 0.5, c);
    const float sa = c[3] * a;
    if (sa <= 0) continue;
    float* d = row + 4 * x;
    const float k = 1 - sa;
    d[0] = c[0] * a + k * d[0];
    d[1] = c[1] * a + k * d[1];
    d[2] = c[2] * a + k * d[2];
    d[3] = sa + k * d[3];
  }
}

}  // namespace

RenderOptions fit_options(const svg::Scene& scene, int width, int height) {
  RenderOptions o;
  o.width = width;
  o.height = height;
  const double sx = scene.width > 0 ? width / scene.width : 1, sy = scene.height > 0 ? height / scene.height : 1;
  o.view = svg::Affine::scale(sx, sy);
  return o;
}

at::Tensor render_scene(const svg::Scene& scene, const RenderOptions& o) {
  ANICLIPART_CHECK(o.width > 0 && o.height > 0 && o.width <= 16384 && o.height <= 16384,
                   "output size must be in 1..16384 per side, got ", o.width, "x", o.height);
  ANICLIPART_CHECK(o.tolerance > 0, "tolerance must be positive");
  // Group table: the scene's opacity groups, then one per element whose fill and stroke are both
  // painted with an element opacity below 1 (they fade together).
  std::vector<Group> groups;
  for (const auto& g : scene.opacity_groups) groups.push_back({g.opacity, g.parent});
  std::vector<Layer> layers;
  for (const auto& p : scene.paths) {
    const bool fill = p.fill.visible() && !p.contours.empty(), stroke = p.stroke.visible() && p.stroke_style.width > 0;
    if (!fill && !stroke) continue;
    int group = p.opacity_group;
    float op = p.opacity;
    if (fill && stroke && p.opacity < 1) {
      groups.push_back({p.opacity, group});
      group = static_cast<int>(groups.size()) - 1;
      op = 1;
    }
    if (fill) layers.push_back({&p, false, group, op});
    if (stroke) layers.push_back({&p, true, group, op});
  }
  std::vector<std::vector<int>> chains(layers.size());
  for (size_t i = 0; i < layers.size(); ++i) {
    for (int g = layers[i].group; g >= 0; g = groups[g].parent) chains[i].push_back(g);
    std::reverse(chains[i].begin(), chains[i].end());
  }

  std::vector<RowState> rows(o.height);
  const svg::Rgba bg = o.background;
  for (auto& r : rows) {
    r.bufs.emplace_back(static_cast<size_t>(o.width) * 4);
    float* d = r.bufs[0].data();
    for (int x = 0; x < o.width; ++x) {
      d[4 * x] = bg.r * bg.a, d[4 * x + 1] = bg.g * bg.a, d[4 * x + 2] = bg.b * bg.a, d[4 * x + 3] = bg.a;
    }
  }
  // Masks are built for chunks of layers whose total size stays bounded.
  const size_t budget = size_t(64) << 20;  // floats
  size_t begin = 0;
  while (begin < layers.size()) {
    size_t end = begin + 1;
    const size_t per_layer = static_cast<size_t>(o.width + 1) * o.height;
    size_t used = per_layer;
    while (end < layers.size() && used + per_layer <= budget) ++end, used += per_layer;
    std::vector<Mask> masks(end - begin);
    at::parallel_for(0, static_cast<int64_t>(end - begin), 1, [&](int64_t b, int64_t e) {
      for (int64_t i = b; i < e; ++i) masks[i] = build_mask(layers[begin + i], o);
    });
    at::parallel_for(0, o.height, 8, [&](int64_t b, int64_t e) {
      for (int64_t y = b; y < e; ++y) {
        RowState& s = rows[y];
        for (size_t i = 0; i < masks.size(); ++i) {
          const Mask& m = masks[i];
          if (m.cov.empty() || y < m.y0 || y >= m.y0 + m.h) continue;
          enter_chain(s, chains[begin + i], groups, o.width);
          composite_mask(m, static_cast<int>(y), s.bufs.back().data());
        }
      }
    });
    begin = end;
  }
  at::Tensor out = at::empty({o.height, o.width, 4}, at::kFloat);
  float* dst = out.data_ptr<float>();
  at::parallel_for(0, o.height, 16, [&](int64_t b, int64_t e) {
    for (int64_t y = b; y < e; ++y) {
      RowState& s = rows[y];
      while (!s.chain.empty()) pop_group(s, groups);
      std::copy(s.bufs[0].begin(), s.bufs[0].end(), dst + static_cast<size_t>(y) * o.width * 4);
    }
  });
  return out;
}

at::Tensor to_straight_rgba8(const at::Tensor& premultiplied) {
  ANICLIPART_CHECK(premultiplied.dim() == 3 && premultiplied.size(2) == 4 && premultiplied.scalar_type() == at::kFloat,
                   "image must be [H, W, 4] float32");
  at::Tensor src = premultiplied.contiguous();
  at::Tensor out = at::empty(src.sizes(), at::kByte);
  const float* s = src.data_ptr<float>();
  uint8_t* d = out.data_ptr<uint8_t>();
  const int64_t n = src.numel() / 4;
  at::parallel_for(0, n, 4096, [&](int64_t b, int64_t e) {
    for (int64_t i = b; i < e; ++i) {
      const float a = std::clamp(s[4 * i + 3], 0.0f, 1.0f);
      for (int c = 0; c < 3; ++c) {
        const float v = a > 0 ? std::clamp(s[4 * i + c] / a, 0.0f, 1.0f) : 0.0f;
        d[4 * i + c] = static_cast<uint8_t>(std::lround(v * 255.0f));
      }
      d[4 * i + 3] = static_cast<uint8_t>(std::lround(a * 255.0f));
    }
  });
  return out;
}

}  // namespace aniclipart::raster
