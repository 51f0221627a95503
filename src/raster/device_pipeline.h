// Host side of the batched device rasterizer (device_kernels.h): builds every frame's layer geometry
// on the host, packs it into flat arrays, runs the kernels through a Backend, and takes the vertex
// gradients back to the control points. Include only from .cpp files: the Backend is
//   HostBackend (host_backend.h: the kernels in a loop, for tests) or
//   CudaBackend (cuda_backend.h: the kernels on a GPU).
// A Backend provides alloc<U>(n) (zeroed, freed with the backend), upload(dst, host, n),
// download(host, src, n), launch(n, functor) and exclusive_scan(in, out, n) → total.
#pragma once

#include <ATen/Parallel.h>

#include <algorithm>
#include <cstdint>
#include <vector>

#include "aniclipart/core/error.h"
#include "device_kernels.h"
#include "layer_geometry.h"
#include "paint_kernel.h"

namespace aniclipart::raster::device {

/// Everything the kernels read, packed on the host (device_kernels.h's Batch, as host arrays).
template <typename T>
struct HostBatch {
  int frames = 0, layers = 0, width = 0, height = 0;
  T background[4] = {0, 0, 0, 0};
  std::vector<LayerInfo> layer_info;
  std::vector<int> chains;
  std::vector<float> group_opacity;
  std::vector<int> group_role, group_has_mask;
  std::vector<PaintParams> paints;
  std::vector<float> stop_offsets, stop_colors;
  std::vector<GridBox> grids;     ///< [F · L]
  std::vector<double> vertices;   ///< [V, 2], frame by frame, layer by layer, polygon by polygon
  std::vector<Edge> edges;
  std::vector<GridRow> rows;
  std::vector<int64_t> first_vertex;  ///< [F · L] the (frame, layer)'s first vertex in `vertices`
  int64_t wbar_size = 0;
};

/// Builds the geometry of every layer of F frames (points [F, N, 2], output pixels), in parallel;
/// grids are not accumulated (the device does that). geo[f][l].
template <typename T>
std::vector<std::vector<LayerGeometry<T>>> build_frames(const RasterLayout& layout, const T* points, int64_t frames,
                                                        bool with_derivatives) {
  const int64_t L = static_cast<int64_t>(layout.layers.size());
  std::vector<std::vector<LayerGeometry<T>>> geo(frames, std::vector<LayerGeometry<T>>(L));
  at::parallel_for(0, frames * L, 1, [&](int64_t b, int64_t e) {
    for (int64_t i = b; i < e; ++i) {
      const int64_t f = i / L, l = i % L;
      geo[f][l] = build_layer_geometry<T>(layout, layout.layers[l], points + f * layout.point_count * 2,
                                          with_derivatives, /*accumulate=*/false);
    }
  });
  return geo;
}

/// Packs the layout's static tables and the frames' geometry.
template <typename T>
HostBatch<T> pack_batch(const RasterLayout& layout, const std::vector<std::vector<LayerGeometry<T>>>& geo) {
  HostBatch<T> h;
  h.frames = static_cast<int>(geo.size());
  h.layers = static_cast<int>(layout.layers.size());
  h.width = layout.width;
  h.height = layout.height;
  const svg::Rgba bg = layout.background;
  h.background[0] = T(bg.r * bg.a), h.background[1] = T(bg.g * bg.a), h.background[2] = T(bg.b * bg.a);
  h.background[3] = T(bg.a);
  for (const auto& g : layout.groups) {
    h.group_opacity.push_back(g.opacity);
    h.group_role.push_back(static_cast<int>(g.role));
    h.group_has_mask.push_back(g.has_mask ? 1 : 0);
  }
  for (const LayerSpec& spec : layout.layers) {
    LayerInfo info;
    info.evenodd = !spec.stroke && spec.fill_rule == svg::FillRule::EvenOdd;
    info.gradient = spec.gradient;
    std::vector<int> chain;
    for (int g = spec.group; g >= 0; g = layout.groups[g].parent) chain.push_back(g);
    ANICLIPART_CHECK(static_cast<int>(chain.size()) <= kMaxGroupDepth, "the scene nests opacity groups ",
                     chain.size(), " deep; the device rasterizer composites at most ", kMaxGroupDepth);
    info.chain_first = static_cast<int>(h.chains.size());
    info.chain_count = static_cast<int>(chain.size());
    h.chains.insert(h.chains.end(), chain.rbegin(), chain.rend());
    h.layer_info.push_back(info);
    PaintParams p;
    if (spec.gradient) {
      svg::Paint paint = spec.paint;
      paint.opacity = 1;
      const PaintSampler s = make_paint_sampler(paint, svg::Affine{});
      p = s.params;
      p.stop_first = static_cast<int>(h.stop_offsets.size());
      h.stop_offsets.insert(h.stop_offsets.end(), s.offsets.begin(), s.offsets.end());
      h.stop_colors.insert(h.stop_colors.end(), s.colors.begin(), s.colors.end());
      h.stop_offsets.resize(h.stop_colors.size() / 4, 0.f);  // a picture's texels have no offsets
    }
    h.paints.push_back(p);
  }
  if (h.stop_offsets.empty()) {  // the kernels always get a valid (unused) stop table
    h.stop_offsets.push_back(0);
    h.stop_colors.assign(4, 0.f);
  }
  h.grids.resize(static_cast<size_t>(h.frames) * h.layers);
  h.first_vertex.resize(h.grids.size());
  for (int f = 0; f < h.frames; ++f)
    for (int l = 0; l < h.layers; ++l) {
      const LayerGeometry<T>& g = geo[f][l];
      const int grid = f * h.layers + l;
      h.first_vertex[grid] = static_cast<int64_t>(h.vertices.size() / 2);
      if (g.empty()) continue;
      GridBox& box = h.grids[grid];
      box.offset = h.wbar_size;
      box.x0 = g.x0, box.y0 = g.y0, box.w = g.w, box.h = g.h;
      for (int r = 0; r < g.h; ++r) h.rows.push_back({h.wbar_size + static_cast<int64_t>(r) * (g.w + 1), g.w});
      h.wbar_size += static_cast<int64_t>(g.h) * (g.w + 1);
      for (const auto& poly : g.polys) {
        const int64_t first = static_cast<int64_t>(h.vertices.size() / 2);
        const int64_t n = static_cast<int64_t>(poly.size());
        ANICLIPART_CHECK(first + n < (int64_t(1) << 31), "too many polygon vertices for one device batch");
        for (const auto& v : poly) h.vertices.push_back(v.x), h.vertices.push_back(v.y);
        for (int64_t i = 0; i < n; ++i)
          h.edges.push_back({static_cast<int32_t>(first + i), static_cast<int32_t>(first + (i + 1) % n), grid});
      }
    }
  return h;
}

/// Copies the packed batch into the backend and returns the kernels' view of it (W̄ zeroed).
template <class B, typename T>
Batch<T> upload_batch(B& be, const HostBatch<T>& h, const T* colors) {
  Batch<T> b;
  b.frames = h.frames, b.layers = h.layers, b.width = h.width, b.height = h.height;
  for (int c = 0; c < 4; ++c) b.background[c] = h.background[c];
  b.layer_info = be.upload(h.layer_info);
  b.chains = be.upload(h.chains);
  b.group_opacity = be.upload(h.group_opacity);
  b.group_role = be.upload(h.group_role);
  b.group_has_mask = be.upload(h.group_has_mask);
  b.paints = be.upload(h.paints);
  b.stop_offsets = be.upload(h.stop_offsets);
  b.stop_colors = be.upload(h.stop_colors);
  b.grids = be.upload(h.grids);
  b.vertices = be.upload(h.vertices);
  b.edges = be.upload(h.edges);
  b.rows = be.upload(h.rows);
  b.colors = colors;
  b.wbar = be.template alloc<T>(static_cast<size_t>(std::max<int64_t>(h.wbar_size, 1)));
  return b;
}

/// Runs AccumulateEdges and PrefixRows: afterwards b.wbar holds every grid's W̄.
template <class B, typename T>
void accumulate_grids(B& be, const HostBatch<T>& h, const Batch<T>& b) {
  be.launch(static_cast<int64_t>(h.edges.size()), AccumulateEdges<T>{b});
  be.launch(static_cast<int64_t>(h.rows.size()), PrefixRows<T>{b});
}

/// Renders F frames. points_host [F, N, 2] (host memory, output pixels); colors [L, 4] and
/// out [F, H, W, 4] (premultiplied) in the backend's memory.
template <class B, typename T>
void device_forward(B& be, const RasterLayout& layout, const T* points_host, int64_t frames, const T* colors,
                    T* out) {
  const auto geo = build_frames(layout, points_host, frames, false);
  const HostBatch<T> h = pack_batch(layout, geo);
  const Batch<T> b = upload_batch(be, h, colors);
  accumulate_grids(be, h, b);
  be.launch(frames * layout.width * static_cast<int64_t>(layout.height), CompositePixels<T>{b, out});
}

/// Backward of F frames: given grad_out [F, H, W, 4] (backend memory), adds ∂L/∂points into
/// grad_points_host [F, N, 2] (host memory) and ∂L/∂colors per frame into grad_colors [F, L, 4]
/// (backend memory); both accumulate, the caller zeroes them. Returns false, having changed
/// nothing, when the pixels' tapes would need more than tape_budget bytes (split the frames).
template <class B, typename T>
bool device_backward(B& be, const RasterLayout& layout, const T* points_host, int64_t frames, const T* colors,
                     const T* grad_out, T* grad_points_host, T* grad_colors, size_t tape_budget) {
  const auto geo = build_frames(layout, points_host, frames, true);
  const HostBatch<T> h = pack_batch(layout, geo);
  const Batch<T> b = upload_batch(be, h, colors);
  accumulate_grids(be, h, b);
  const int64_t P = frames * layout.width * static_cast<int64_t>(layout.height);
  int64_t* counts = be.template alloc<int64_t>(static_cast<size_t>(P));
  be.launch(P, CountTape<T>{b, counts});
  int64_t* offsets = be.template alloc<int64_t>(static_cast<size_t>(P));
  const int64_t entries = be.exclusive_scan(counts, offsets, P);
  if (static_cast<double>(entries) * sizeof(TapeEntry<T>) > static_cast<double>(tape_budget)) return false;
  BackwardPixels<T> k;
  k.b = b;
  k.grad_out = grad_out;
  k.tape_offset = offsets;
  k.tape = be.template alloc<TapeEntry<T>>(static_cast<size_t>(std::max<int64_t>(entries, 1)));
  k.gw = be.template alloc<T>(static_cast<size_t>(std::max<int64_t>(h.wbar_size, 1)));
  k.grad_colors = grad_colors;
  be.launch(P, k);
  const size_t V = h.vertices.size() / 2;
  double* dv = be.template alloc<double>(std::max<size_t>(2 * V, 1));
  be.launch(static_cast<int64_t>(h.edges.size()), EdgeGradients<T>{b, k.gw, dv});
  std::vector<double> dv_host(2 * V);
  if (V > 0) be.download(dv_host.data(), dv, 2 * V);
  // Unpack per (frame, layer) and go back to the control points.
  at::parallel_for(0, frames, 1, [&](int64_t fb, int64_t fe) {
    std::vector<std::vector<svg::Vec2>> dvl;
    for (int64_t f = fb; f < fe; ++f)
      for (int l = 0; l < h.layers; ++l) {
        const LayerGeometry<T>& g = geo[f][l];
        if (g.empty()) continue;
        size_t v = static_cast<size_t>(h.first_vertex[f * h.layers + l]);
        dvl.resize(g.polys.size());
        for (size_t p = 0; p < g.polys.size(); ++p) {
          dvl[p].resize(g.polys[p].size());
          for (auto& d : dvl[p]) {
            d = {dv_host[2 * v], dv_host[2 * v + 1]};
            ++v;
          }
        }
        scatter_polygon_gradients(layout.layers[l], g, dvl, grad_points_host + f * layout.point_count * 2);
      }
  });
  return true;
}

/// device_backward over all F frames in as few runs as the tape budget allows: all frames at once,
/// else halves, quarters, … down to one frame per run (which always runs). `with_backend(fn)` calls
/// fn(backend) with a fresh backend, so each run's memory is returned before the next.
template <typename T, typename WithBackend>
void device_backward_in_chunks(WithBackend&& with_backend, const RasterLayout& layout, const T* points_host,
                               int64_t frames, const T* colors, const T* grad_out, T* grad_points_host,
                               T* grad_colors, size_t tape_budget = kDefaultTapeBudget) {
  const int64_t point_stride = layout.point_count * 2;
  const int64_t image_stride = static_cast<int64_t>(layout.width) * layout.height * 4;
  const int64_t color_stride = static_cast<int64_t>(layout.layers.size()) * 4;
  int64_t first = 0, chunk = frames;
  while (first < frames) {
    const int64_t n = std::min(chunk, frames - first);
    bool done = false;
    with_backend([&](auto& be) {
      done = device_backward(be, layout, points_host + first * point_stride, n, colors,
                             grad_out + first * image_stride, grad_points_host + first * point_stride,
                             grad_colors + first * color_stride, n > 1 ? tape_budget : SIZE_MAX);
    });
    if (done)
      first += n;
    else
      chunk = std::max<int64_t>(1, n / 2);
  }
}

}  // namespace aniclipart::raster::device
