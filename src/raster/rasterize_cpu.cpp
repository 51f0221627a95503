// Forward: coverage grids per layer (parallel over layers), compositing per row with a stack of
// opacity-group buffers (parallel over rows). Backward: per pixel, the forward is replayed over the
// layers covering it (a small tape) and run in reverse, giving ∂L/∂W̄ per layer pixel and ∂L/∂colour;
// then every polygon edge gathers ∂L/∂W̄ over the cells it crosses (the exact boundary derivative),
// and the chain rule goes back through the stroke outline and the flattening to the control points.
#include "rasterize_cpu.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <mutex>
#include <vector>

#include "coverage_kernel.h"
#include "layer_geometry.h"
#include "paint_kernel.h"
#include "parallel.h"

namespace aniclipart::raster {
namespace {

template <typename T> using Px = std::array<T, 4>;

std::vector<std::vector<int>> group_chains(const RasterLayout& layout) {
  std::vector<std::vector<int>> chains(layout.layers.size());
  for (size_t i = 0; i < layout.layers.size(); ++i) {
    for (int g = layout.layers[i].group; g >= 0; g = layout.groups[g].parent) chains[i].push_back(g);
    std::reverse(chains[i].begin(), chains[i].end());
  }
  return chains;
}

std::vector<PaintSampler> gradient_samplers(const RasterLayout& layout) {
  std::vector<PaintSampler> s(layout.layers.size());
  for (size_t i = 0; i < layout.layers.size(); ++i) {
    if (!layout.layers[i].gradient) continue;
    svg::Paint p = layout.layers[i].paint;
    p.opacity = 1;
    s[i] = make_paint_sampler(p, svg::Affine{});
  }
  return s;
}

// Premultiplied layer colour at pixel (x, y): the solid colour, or the gradient times alpha.
// `q` receives the opacity-1 gradient colour (for the alpha gradient) when the layer is a gradient.
template <typename T>
inline Px<T> layer_color(const LayerSpec& l, const PaintSampler& s, const T* c, int x, int y, Px<T>* q = nullptr) {
  Px<T> k, g{};
  layer_paint(c, l.gradient ? &s.params : nullptr, s.offsets.data(), s.colors.data(), x, y, k.data(), g.data());
  if (q) *q = g;
  return k;
}

template <typename T>
std::vector<LayerGeometry<T>> build_all(const RasterLayout& layout, const T* points, bool derivs) {
  std::vector<LayerGeometry<T>> geo(layout.layers.size());
  parallel_for(0, static_cast<int64_t>(geo.size()), 1, [&](int64_t b, int64_t e) {
    for (int64_t i = b; i < e; ++i) geo[i] = build_layer_geometry<T>(layout, layout.layers[i], points, derivs);
  });
  return geo;
}

template <typename T>
inline T wbar_at(const LayerGeometry<T>& g, int x, int y) {
  return g.wbar[static_cast<size_t>(y - g.y0) * (g.w + 1) + (x - g.x0)];
}

template <typename T>
inline bool covers(const LayerGeometry<T>& g, int x, int y) {
  return !g.empty() && y >= g.y0 && y < g.y0 + g.h && x >= g.x0 && x < g.x0 + g.w;
}

}  // namespace

template <typename T>
void rasterize_forward_cpu(const RasterLayout& layout, const T* points, const T* colors, T* out) {
  const auto geo = build_all(layout, points, false);
  const auto chains = group_chains(layout);
  const auto samplers = gradient_samplers(layout);
  const int W = layout.width;
  const svg::Rgba bg = layout.background;
  parallel_for(0, layout.height, 4, [&](int64_t yb, int64_t ye) {
    std::vector<std::vector<T>> bufs, masks;  // per open level: RGBA row, and its mask's value per pixel
    std::vector<int> chain;
    for (int64_t yy = yb; yy < ye; ++yy) {
      const int y = static_cast<int>(yy);
      bufs.assign(1, std::vector<T>(static_cast<size_t>(W) * 4));
      masks.assign(1, std::vector<T>());
      chain.clear();
      for (int x = 0; x < W; ++x) {
        bufs[0][4 * x] = T(bg.r * bg.a), bufs[0][4 * x + 1] = T(bg.g * bg.a);
        bufs[0][4 * x + 2] = T(bg.b * bg.a), bufs[0][4 * x + 3] = T(bg.a);
      }
      auto pop = [&] {
        const GroupSpec& gs = layout.groups[chain.back()];
        const T op = T(gs.opacity);
        const std::vector<T>& child = bufs.back();
        const std::vector<T>& own_mask = masks.back();
        std::vector<T>& parent = bufs[bufs.size() - 2];
        std::vector<T>& parent_mask = masks[masks.size() - 2];
        const int role = static_cast<int>(gs.role);
        for (size_t i = 0; i < child.size(); i += 4) {
          const T f = group_factor(op, gs.has_mask, gs.has_mask ? own_mask[i / 4] : T(0));
          if (role == kContentGroup) close_group(child.data() + i, parent.data() + i, f);
          else parent_mask[i / 4] = f * mask_value(child.data() + i, role);
        }
        bufs.pop_back();
        masks.pop_back();
        chain.pop_back();
      };
      for (size_t l = 0; l < geo.size(); ++l) {
        const LayerGeometry<T>& g = geo[l];
        if (g.empty() || y < g.y0 || y >= g.y0 + g.h) continue;
        const auto& want = chains[l];
        size_t common = 0;
        while (common < chain.size() && common < want.size() && chain[common] == want[common]) ++common;
        while (chain.size() > common) pop();
        for (size_t k = common; k < want.size(); ++k) {
          chain.push_back(want[k]);
          bufs.emplace_back(static_cast<size_t>(W) * 4, T(0));
          masks.emplace_back(layout.groups[want[k]].has_mask ? static_cast<size_t>(W) : 0, T(0));
        }
        const bool evenodd = !layout.layers[l].stroke && layout.layers[l].fill_rule == svg::FillRule::EvenOdd;
        T* row = bufs.back().data();
        const T* wrow = g.wbar.data() + static_cast<size_t>(y - g.y0) * (g.w + 1);
        for (int i = 0; i < g.w; ++i) {
          const T alpha = coverage_from_winding(wrow[i], evenodd);
          if (!(alpha > T(0))) continue;
          const int x = g.x0 + i;
          const Px<T> k = layer_color(layout.layers[l], samplers[l], colors + 4 * l, x, y);
          paint_over(k.data(), alpha, row + 4 * x);
        }
      }
      while (!chain.empty()) pop();
      std::copy(bufs[0].begin(), bufs[0].end(), out + static_cast<size_t>(y) * W * 4);
    }
  });
}

namespace {

enum class Op { Layer, Push, Pop };
template <typename T>
struct TapeEntry {
  Op op;
  int id;
  Px<T> before{}, child{};
  T alpha = 0, slope = 0;
};

template <typename T>
T dot4(const Px<T>& a, const Px<T>& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
}

// ∂L/∂(vertex) for every vertex of every polygon of one layer, from ∂L/∂W̄ on its grid.
template <typename T>
void edge_gradients(const LayerGeometry<T>& g, const std::vector<T>& gw, std::vector<std::vector<svg::Vec2>>& dv) {
  CoverageGrid<T> grid{nullptr, g.x0, g.y0, g.w, g.h};
  dv.resize(g.polys.size());
  for (size_t p = 0; p < g.polys.size(); ++p) {
    const auto& poly = g.polys[p];
    const size_t n = poly.size();
    dv[p].assign(n, {0, 0});
    for (size_t i = 0; i < n; ++i) {
      const svg::Vec2 a = poly[i], b = poly[(i + 1) % n];
      double grad[4] = {0, 0, 0, 0};
      edge_vertex_gradients<T>(grid, gw.data(), a.x, a.y, b.x, b.y, grad);
      dv[p][i].x += grad[0], dv[p][i].y += grad[1];
      dv[p][(i + 1) % n].x += grad[2], dv[p][(i + 1) % n].y += grad[3];
    }
  }
}

}  // namespace

template <typename T>
void rasterize_backward_cpu(const RasterLayout& layout, const T* points, const T* colors, const T* grad_out,
                            T* grad_points, T* grad_colors) {
  const auto geo = build_all(layout, points, true);
  const auto chains = group_chains(layout);
  const auto samplers = gradient_samplers(layout);
  const int W = layout.width;
  const size_t L = layout.layers.size();
  const svg::Rgba bg = layout.background;
  std::vector<std::vector<T>> gw(L);
  for (size_t l = 0; l < L; ++l) gw[l].assign(geo[l].wbar.size(), T(0));
  // Colour gradients per band of rows, summed in row order after the loop: the same sums whatever
  // order the bands finish in (the result is bit-for-bit reproducible).
  std::mutex color_mutex;
  std::vector<std::pair<int64_t, std::vector<T>>> band_colors;

  parallel_for(0, layout.height, 4, [&](int64_t yb, int64_t ye) {
    std::vector<T> gcol(L * 4, T(0));
    std::vector<TapeEntry<T>> tape;
    std::vector<Px<T>> st, gst;
    std::vector<T> smask, gmask;  // per open level: its mask's value / ∂L/∂(that value)
    std::vector<int> chain, row_layers;
    for (int64_t yy = yb; yy < ye; ++yy) {
      const int y = static_cast<int>(yy);
      row_layers.clear();
      for (size_t l = 0; l < L; ++l)
        if (!geo[l].empty() && y >= geo[l].y0 && y < geo[l].y0 + geo[l].h) row_layers.push_back(static_cast<int>(l));
      if (row_layers.empty()) continue;
      int x_begin = W, x_end = 0;  // the row's covered span
      for (int l : row_layers) {
        x_begin = std::min(x_begin, geo[l].x0);
        x_end = std::max(x_end, geo[l].x0 + geo[l].w);
      }
      for (int x = x_begin; x < x_end; ++x) {
        // Replay the forward at this pixel, recording the tape.
        tape.clear();
        st.assign(1, Px<T>{T(bg.r * bg.a), T(bg.g * bg.a), T(bg.b * bg.a), T(bg.a)});
        smask.assign(1, T(0));
        chain.clear();
        auto pop = [&] {
          const int gid = chain.back();
          const GroupSpec& gs = layout.groups[gid];
          const int role = static_cast<int>(gs.role);
          TapeEntry<T> e{Op::Pop, gid};
          e.child = st.back();
          e.alpha = group_factor(T(gs.opacity), gs.has_mask, smask.back());  // F
          st.pop_back();
          smask.pop_back();
          e.before = st.back();
          if (role == kContentGroup) {
            close_group(e.child.data(), st.back().data(), e.alpha);
          } else {
            e.slope = mask_value(e.child.data(), role);
            smask.back() = e.alpha * e.slope;
          }
          tape.push_back(e);
          chain.pop_back();
        };
        for (int l : row_layers) {
          const LayerGeometry<T>& g = geo[l];
          if (x < g.x0 || x >= g.x0 + g.w) continue;
          const bool evenodd = !layout.layers[l].stroke && layout.layers[l].fill_rule == svg::FillRule::EvenOdd;
          const T wbar = wbar_at(g, x, y);
          if (wbar == T(0)) continue;  // no cover, and no slope: the layer does not touch this pixel
          T alpha, slope;
          coverage_and_slope(wbar, evenodd, alpha, slope);
          const auto& want = chains[l];
          size_t common = 0;
          while (common < chain.size() && common < want.size() && chain[common] == want[common]) ++common;
          while (chain.size() > common) pop();
          for (size_t k = common; k < want.size(); ++k) {
            chain.push_back(want[k]);
            st.push_back(Px<T>{});
            smask.push_back(T(0));
            tape.push_back(TapeEntry<T>{Op::Push, want[k]});
          }
          TapeEntry<T> e{Op::Layer, l};
          e.before = st.back();
          e.alpha = alpha;
          e.slope = slope;
          const Px<T> k = layer_color(layout.layers[l], samplers[l], colors + 4 * l, x, y);
          paint_over(k.data(), alpha, st.back().data());
          tape.push_back(e);
        }
        if (tape.empty()) continue;
        while (!chain.empty()) pop();
        // Reverse.
        const T* go = grad_out + (static_cast<size_t>(y) * W + x) * 4;
        gst.assign(1, Px<T>{go[0], go[1], go[2], go[3]});
        gmask.assign(1, T(0));
        for (auto it = tape.rbegin(); it != tape.rend(); ++it) {
          if (it->op == Op::Pop) {
            const GroupSpec& gs = layout.groups[it->id];
            const int role = static_cast<int>(gs.role);
            const T F = it->alpha;
            Px<T> gc;
            T gF;  // ∂L/∂F
            if (role == kContentGroup) {
              const Px<T> g = gst.back();
              for (int c = 0; c < 4; ++c) {
                gst.back()[c] = (T(1) - F * it->child[3]) * g[c];
                gc[c] = F * g[c];
              }
              gc[3] -= F * dot4(g, it->before);
              gF = dot4(g, it->child) - it->child[3] * dot4(g, it->before);
            } else {
              // parent's mask value = F · mask_value(child): ∂L/∂(that value) is the parent's gmask.
              const T gm = gmask.back();
              mask_value_grad(role, gm * F, gc.data());
              gF = gm * it->slope;
            }
            gst.push_back(gc);
            gmask.push_back(gs.has_mask ? gF * T(gs.opacity) : T(0));
          } else if (it->op == Op::Push) {
            gst.pop_back();
            gmask.pop_back();
          } else {
            const int l = it->id;
            const LayerSpec& spec = layout.layers[l];
            Px<T> q{};
            const Px<T> k = layer_color(spec, samplers[l], colors + 4 * l, x, y, &q);
            const Px<T> g = gst.back();
            Px<T> gs = g;
            gs[3] -= dot4(g, it->before);
            const T keep = T(1) - it->alpha * k[3];
            for (int c = 0; c < 4; ++c) gst.back()[c] = keep * g[c];
            const T galpha = dot4(gs, k);
            const LayerGeometry<T>& geom = geo[l];
            gw[l][static_cast<size_t>(y - geom.y0) * (geom.w + 1) + (x - geom.x0)] = galpha * it->slope;
            // ∂L/∂k = α·gs, then through the colour parameters.
            const T* c = colors + 4 * l;
            T* gc = gcol.data() + 4 * l;
            const T a = it->alpha;
            if (!spec.gradient) {
              gc[0] += a * gs[0] * c[3];
              gc[1] += a * gs[1] * c[3];
              gc[2] += a * gs[2] * c[3];
              gc[3] += a * (gs[0] * c[0] + gs[1] * c[1] + gs[2] * c[2] + gs[3]);
            } else {
              gc[3] += a * dot4(gs, q);
            }
          }
        }
      }
    }
    std::lock_guard<std::mutex> lock(color_mutex);
    band_colors.emplace_back(yb, std::move(gcol));
  });
  std::sort(band_colors.begin(), band_colors.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
  for (const auto& band : band_colors)
    for (size_t i = 0; i < band.second.size(); ++i) grad_colors[i] += band.second[i];

  // Edge pass, parallel over paths (a path's points are touched only by its own layers).
  std::vector<std::vector<int>> layers_of_path(layout.paths.size());
  for (size_t l = 0; l < L; ++l) layers_of_path[layout.layers[l].path].push_back(static_cast<int>(l));
  parallel_for(0, static_cast<int64_t>(layout.paths.size()), 1, [&](int64_t pb, int64_t pe) {
    std::vector<std::vector<svg::Vec2>> dv;
    for (int64_t p = pb; p < pe; ++p) {
      for (int l : layers_of_path[p]) {
        const LayerGeometry<T>& g = geo[l];
        if (g.empty()) continue;
        edge_gradients(g, gw[l], dv);
        scatter_polygon_gradients(layout.layers[l], g, dv, grad_points);
      }
    }
  });
}

template void rasterize_forward_cpu<float>(const RasterLayout&, const float*, const float*, float*);
template void rasterize_forward_cpu<double>(const RasterLayout&, const double*, const double*, double*);
template void rasterize_backward_cpu<float>(const RasterLayout&, const float*, const float*, const float*, float*, float*);
template void rasterize_backward_cpu<double>(const RasterLayout&, const double*, const double*, const double*, double*,
                                             double*);

}  // namespace aniclipart::raster
