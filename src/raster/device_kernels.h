// The rasterizer's data-parallel kernels for a whole batch of frames at once: plain data and
// __host__ __device__ functors, no framework. The CUDA backend (cuda_backend.cu) launches each functor
// over its index range on the GPU; the host backend (host_backend.h) runs the very same functors in a
// loop, which is how the tests check this code path without a GPU against the CPU kernels
// (rasterize_cpu.cpp), whose math it shares (coverage_kernel.h, paint_kernel.h).
//
// Pipeline (device_pipeline.h drives it): the host flattens and outlines every layer of every frame
// into polygons (the part that branches per path) and packs them; then, on the device,
//   forward:  AccumulateEdges (one index per polygon edge) → PrefixRows (one per grid row) →
//             CompositePixels (one per output pixel)
//   backward: AccumulateEdges → PrefixRows → CountTape (per pixel) → exclusive scan → BackwardPixels
//             (per pixel: replay the compositing into the pixel's tape slice, then run it in
//             reverse, giving ∂L/∂W̄ per layer cell and ∂L/∂colour) → EdgeGradients (per edge:
//             ∂L/∂vertex); the host takes ∂L/∂vertex back through outlines and flattening.
#pragma once

#include <cstddef>
#include <cstdint>

#include "coverage_kernel.h"
#include "paint_kernel.h"

namespace aniclipart::raster::device {

/// Deepest nesting of opacity groups a device kernel composites (a per-thread stack).
constexpr int kMaxGroupDepth = 16;

/// The tape memory one device backward may use before the frames are split into runs (bytes).
constexpr size_t kDefaultTapeBudget = size_t(2) << 30;

/// The coverage grid of one (frame, layer): its cells start at `offset` in the batch's W̄ buffer,
/// h rows of (w + 1) values; w = h = 0 when the layer shows nothing in that frame.
struct GridBox {
  int64_t offset = 0;
  int x0 = 0, y0 = 0, w = 0, h = 0;
};

/// Static data of one layer (the same in every frame).
struct LayerInfo {
  int evenodd = 0;                        ///< 1: evenodd fill rule (fills only)
  int gradient = 0;                       ///< 1: colour from `paints[layer]` times alpha
  int chain_first = 0, chain_count = 0;   ///< its opacity groups, outermost first, in `chains`
};

/// One polygon edge a → b: vertex indices into the batch's vertex array and the grid it covers.
struct Edge {
  int32_t a = 0, b = 0;
  int32_t grid = 0;  ///< frame · L + layer
};

/// One grid row to prefix-sum: its first cell in the W̄ buffer and its width.
struct GridRow {
  int64_t offset = 0;
  int32_t w = 0;
};

/// One step of a pixel's compositing, recorded for its reverse.
template <typename T>
struct TapeEntry {
  enum Op : int { Layer = 0, Push = 1, Pop = 2 };
  int op = Layer;
  int id = 0;  ///< layer index (Layer) or group index (Push, Pop)
  T before[4] = {0, 0, 0, 0};  ///< the buffer before the step (Layer: the layer's; Pop: the parent's)
  T child[4] = {0, 0, 0, 0};   ///< Pop: the closed group's buffer
  T alpha = 0, slope = 0;      ///< Layer: coverage and dα/dW̄; Pop: the group factor F and (mask
                               ///< groups) mask_value(child)
};

/// Every pointer a kernel reads or writes, all in the backend's memory.
template <typename T>
struct Batch {
  int frames = 0, layers = 0, width = 0, height = 0;
  T background[4] = {0, 0, 0, 0};  ///< premultiplied
  const LayerInfo* layer_info = nullptr;   ///< [L]
  const int* chains = nullptr;             ///< group indices, see LayerInfo
  const float* group_opacity = nullptr;    ///< [groups]
  const int* group_role = nullptr;         ///< [groups] GroupRole
  const int* group_has_mask = nullptr;     ///< [groups] 1: one child group is its mask
  const PaintParams* paints = nullptr;     ///< [L] (gradient layers only)
  const float* stop_offsets = nullptr;     ///< stop table
  const float* stop_colors = nullptr;      ///< 4 per stop
  const GridBox* grids = nullptr;          ///< [F · L]
  const double* vertices = nullptr;        ///< [V, 2] polygon vertices, output pixels
  const Edge* edges = nullptr;             ///< [E]
  const GridRow* rows = nullptr;           ///< [R]
  const T* colors = nullptr;               ///< [L, 4] straight RGBA
  T* wbar = nullptr;                       ///< W̄ of every grid
};

template <typename T>
ANICLIPART_HD inline void atomic_add(T* p, T v) {
  AtomicAdd::add(p, v);
}

/// Pixel i of the batch's [F, H, W] grid: its frame and coordinates.
template <typename T>
ANICLIPART_HD inline void pixel_of(const Batch<T>& b, int64_t i, int& f, int& x, int& y) {
  const int64_t plane = static_cast<int64_t>(b.width) * b.height;
  f = static_cast<int>(i / plane);
  y = static_cast<int>((i % plane) / b.width);
  x = static_cast<int>(i % b.width);
}

/// The layer's W̄ at pixel (x, y) of frame f, and whether its grid holds that pixel.
template <typename T>
ANICLIPART_HD inline bool layer_wbar(const Batch<T>& b, int f, int l, int x, int y, int64_t& cell) {
  const GridBox& g = b.grids[static_cast<int64_t>(f) * b.layers + l];
  if (g.w <= 0 || y < g.y0 || y >= g.y0 + g.h || x < g.x0 || x >= g.x0 + g.w) return false;
  cell = g.offset + static_cast<int64_t>(y - g.y0) * (g.w + 1) + (x - g.x0);
  return true;
}

/// Premultiplied colour of layer l at pixel (x, y); q receives the opacity-1 gradient colour.
template <typename T>
ANICLIPART_HD inline void layer_color(const Batch<T>& b, int l, int x, int y, T k[4], T q[4]) {
  layer_paint(b.colors + 4 * l, b.layer_info[l].gradient ? b.paints + l : nullptr, b.stop_offsets, b.stop_colors, x,
              y, k, q);
}

/// Index: one polygon edge. Adds the edge's cover into its grid (atomically).
template <typename T>
struct AccumulateEdges {
  Batch<T> b;
  ANICLIPART_HD void operator()(int64_t i) const {
    const Edge e = b.edges[i];
    const GridBox& g = b.grids[e.grid];
    const CoverageGrid<T> grid{b.wbar + g.offset, g.x0, g.y0, g.w, g.h};
    const double* va = b.vertices + 2 * static_cast<int64_t>(e.a);
    const double* vb = b.vertices + 2 * static_cast<int64_t>(e.b);
    accumulate_edge<T, AtomicAdd>(grid, T(va[0]), T(va[1]), T(vb[0]), T(vb[1]));
  }
};

/// Index: one grid row. Turns its accumulated cover into W̄ (prefix sum along the row).
template <typename T>
struct PrefixRows {
  Batch<T> b;
  ANICLIPART_HD void operator()(int64_t i) const { winding_prefix_sum(b.wbar + b.rows[i].offset, b.rows[i].w); }
};

/// Walks the layers covering pixel (f, x, y) in paint order, keeping the opacity-group chain in
/// step: calls on_pop() before closing the innermost open group, on_push(group) after opening one,
/// on_layer(l, cell) for the layer; ends by closing every open group. Layers whose W̄ is zero at the
/// pixel are skipped (no cover, no slope). Returns false when the groups nest deeper than
/// kMaxGroupDepth (the host checks this beforehand).
template <typename T, typename Pop, typename Push, typename OnLayer>
ANICLIPART_HD inline bool walk_pixel(const Batch<T>& b, int f, int x, int y, Pop&& on_pop, Push&& on_push,
                                     OnLayer&& on_layer) {
  int chain[kMaxGroupDepth];
  int depth = 0;
  for (int l = 0; l < b.layers; ++l) {
    int64_t cell;
    if (!layer_wbar(b, f, l, x, y, cell) || b.wbar[cell] == T(0)) continue;
    const LayerInfo& info = b.layer_info[l];
    if (info.chain_count > kMaxGroupDepth) return false;
    int common = 0;
    while (common < depth && common < info.chain_count && chain[common] == b.chains[info.chain_first + common])
      ++common;
    while (depth > common) {
      on_pop(chain[depth - 1]);
      --depth;
    }
    for (int k = common; k < info.chain_count; ++k) {
      chain[depth++] = b.chains[info.chain_first + k];
      on_push(chain[depth - 1]);
    }
    on_layer(l, cell);
  }
  while (depth > 0) {
    on_pop(chain[depth - 1]);
    --depth;
  }
  return true;
}

/// Closes the innermost open group at a pixel: st[top] into st[top − 1] (content), or into the
/// parent's mask value mask[top − 1] (mask groups). Returns the group factor F; *mv receives
/// mask_value(child) for mask groups.
template <typename T>
ANICLIPART_HD inline T close_level(const Batch<T>& b, int group, T (*st)[4], T* mask, int top, T* mv) {
  const int role = b.group_role[group];
  const T F = group_factor(T(b.group_opacity[group]), b.group_has_mask[group] != 0, mask[top]);
  if (role == kContentGroup) {
    close_group(st[top], st[top - 1], F);
  } else {
    *mv = mask_value(st[top], role);
    mask[top - 1] = F * *mv;
  }
  return F;
}

/// Index: one output pixel (f, y, x) in [F, H, W]. Writes its premultiplied RGBA into out [F, H, W, 4].
template <typename T>
struct CompositePixels {
  Batch<T> b;
  T* out = nullptr;
  ANICLIPART_HD void operator()(int64_t i) const {
    int f, x, y;
    pixel_of(b, i, f, x, y);
    T st[kMaxGroupDepth + 1][4];
    T mask[kMaxGroupDepth + 1];
    int top = 0;
    for (int c = 0; c < 4; ++c) st[0][c] = b.background[c];
    mask[0] = T(0);
    walk_pixel(
        b, f, x, y,
        [&](int group) {
          T mv = T(0);
          close_level(b, group, st, mask, top, &mv);
          --top;
        },
        [&](int) {
          ++top;
          for (int c = 0; c < 4; ++c) st[top][c] = T(0);
          mask[top] = T(0);
        },
        [&](int l, int64_t cell) {
          const T alpha = coverage_from_winding(b.wbar[cell], b.layer_info[l].evenodd != 0);
          if (!(alpha > T(0))) return;
          T k[4], q[4];
          layer_color(b, l, x, y, k, q);
          paint_over(k, alpha, st[top]);
        });
    for (int c = 0; c < 4; ++c) out[4 * i + c] = st[0][c];
  }
};

/// Index: one output pixel. The number of tape entries its backward records.
template <typename T>
struct CountTape {
  Batch<T> b;
  int64_t* counts = nullptr;  ///< [F · H · W]
  ANICLIPART_HD void operator()(int64_t i) const {
    int f, x, y;
    pixel_of(b, i, f, x, y);
    int64_t n = 0;
    walk_pixel(
        b, f, x, y, [&](int) { ++n; }, [&](int) { ++n; }, [&](int, int64_t) { ++n; });
    counts[i] = n;
  }
};

/// Index: one output pixel. Replays its compositing into its tape slice, then reverses it:
/// writes ∂L/∂W̄ of every layer cell it covers into gw (same layout as W̄; one writer per cell)
/// and adds ∂L/∂colour into grad_colors [F, L, 4] (atomically).
template <typename T>
struct BackwardPixels {
  Batch<T> b;
  const T* grad_out = nullptr;       ///< [F, H, W, 4]
  const int64_t* tape_offset = nullptr;  ///< [F · H · W] exclusive scan of CountTape
  TapeEntry<T>* tape = nullptr;
  T* gw = nullptr;
  T* grad_colors = nullptr;

  ANICLIPART_HD static T dot4(const T* a, const T* c) { return a[0] * c[0] + a[1] * c[1] + a[2] * c[2] + a[3] * c[3]; }

  ANICLIPART_HD void operator()(int64_t i) const {
    int f, x, y;
    pixel_of(b, i, f, x, y);
    TapeEntry<T>* t = tape + tape_offset[i];
    int64_t n = 0;
    // Forward replay.
    T st[kMaxGroupDepth + 1][4];
    T mask[kMaxGroupDepth + 1];
    int top = 0;
    for (int c = 0; c < 4; ++c) st[0][c] = b.background[c];
    mask[0] = T(0);
    walk_pixel(
        b, f, x, y,
        [&](int group) {
          TapeEntry<T>& e = t[n++];
          e.op = TapeEntry<T>::Pop;
          e.id = group;
          for (int c = 0; c < 4; ++c) e.child[c] = st[top][c], e.before[c] = st[top - 1][c];
          e.slope = T(0);
          e.alpha = close_level(b, group, st, mask, top, &e.slope);
          --top;
        },
        [&](int group) {
          TapeEntry<T>& e = t[n++];
          e.op = TapeEntry<T>::Push;
          e.id = group;
          ++top;
          for (int c = 0; c < 4; ++c) st[top][c] = T(0);
          mask[top] = T(0);
        },
        [&](int l, int64_t cell) {
          TapeEntry<T>& e = t[n++];
          e.op = TapeEntry<T>::Layer;
          e.id = l;
          coverage_and_slope(b.wbar[cell], b.layer_info[l].evenodd != 0, e.alpha, e.slope);
          for (int c = 0; c < 4; ++c) e.before[c] = st[top][c];
          T k[4], q[4];
          layer_color(b, l, x, y, k, q);
          paint_over(k, e.alpha, st[top]);
        });
    if (n == 0) return;
    // Reverse.
    T gst[kMaxGroupDepth + 1][4];
    T gmask[kMaxGroupDepth + 1];  // ∂L/∂(the level's mask value)
    int gtop = 0;
    for (int c = 0; c < 4; ++c) gst[0][c] = grad_out[4 * i + c];
    gmask[0] = T(0);
    for (int64_t j = n - 1; j >= 0; --j) {
      const TapeEntry<T>& e = t[j];
      if (e.op == TapeEntry<T>::Pop) {
        const int role = b.group_role[e.id];
        const T F = e.alpha;
        T gF;
        if (role == kContentGroup) {
          T g[4];
          for (int c = 0; c < 4; ++c) g[c] = gst[gtop][c];
          for (int c = 0; c < 4; ++c) {
            gst[gtop][c] = (T(1) - F * e.child[3]) * g[c];
            gst[gtop + 1][c] = F * g[c];
          }
          gst[gtop + 1][3] -= F * dot4(g, e.before);
          gF = dot4(g, e.child) - e.child[3] * dot4(g, e.before);
        } else {
          mask_value_grad(role, gmask[gtop] * F, gst[gtop + 1]);
          gF = gmask[gtop] * e.slope;
        }
        gmask[gtop + 1] = b.group_has_mask[e.id] ? gF * T(b.group_opacity[e.id]) : T(0);
        ++gtop;
      } else if (e.op == TapeEntry<T>::Push) {
        --gtop;
      } else {
        const int l = e.id;
        T k[4], q[4] = {0, 0, 0, 0};
        layer_color(b, l, x, y, k, q);
        T g[4], gs[4];
        for (int c = 0; c < 4; ++c) g[c] = gs[c] = gst[gtop][c];
        gs[3] -= dot4(g, e.before);
        const T keep = T(1) - e.alpha * k[3];
        for (int c = 0; c < 4; ++c) gst[gtop][c] = keep * g[c];
        const T galpha = dot4(gs, k);
        int64_t cell = 0;
        layer_wbar(b, f, l, x, y, cell);  // holds: the layer is on the tape
        gw[cell] = galpha * e.slope;
        // ∂L/∂k = α·gs, then through the colour parameters.
        const T* c = b.colors + 4 * l;
        T* gc = grad_colors + (static_cast<int64_t>(f) * b.layers + l) * 4;
        const T a = e.alpha;
        if (!b.layer_info[l].gradient) {
          atomic_add(gc + 0, a * gs[0] * c[3]);
          atomic_add(gc + 1, a * gs[1] * c[3]);
          atomic_add(gc + 2, a * gs[2] * c[3]);
          atomic_add(gc + 3, a * (gs[0] * c[0] + gs[1] * c[1] + gs[2] * c[2] + gs[3]));
        } else {
          atomic_add(gc + 3, a * dot4(gs, q));
        }
      }
    }
  }
};

/// Index: one polygon edge. Gathers ∂L/∂W̄ over the cells it crosses into ∂L/∂(its two vertices),
/// added (atomically) into dv [V, 2].
template <typename T>
struct EdgeGradients {
  Batch<T> b;
  const T* gw = nullptr;
  double* dv = nullptr;
  ANICLIPART_HD void operator()(int64_t i) const {
    const Edge e = b.edges[i];
    const GridBox& g = b.grids[e.grid];
    const CoverageGrid<T> grid{nullptr, g.x0, g.y0, g.w, g.h};
    const double* va = b.vertices + 2 * static_cast<int64_t>(e.a);
    const double* vb = b.vertices + 2 * static_cast<int64_t>(e.b);
    double grad[4] = {0, 0, 0, 0};
    edge_vertex_gradients<T>(grid, gw + g.offset, va[0], va[1], vb[0], vb[1], grad);
    atomic_add(dv + 2 * static_cast<int64_t>(e.a), grad[0]);
    atomic_add(dv + 2 * static_cast<int64_t>(e.a) + 1, grad[1]);
    atomic_add(dv + 2 * static_cast<int64_t>(e.b), grad[2]);
    atomic_add(dv + 2 * static_cast<int64_t>(e.b) + 1, grad[3]);
  }
};

}  // namespace aniclipart::raster::device
