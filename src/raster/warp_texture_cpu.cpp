// CPU kernels of raster::warp_texture (warp_texture_cpu.h) over the shared math of
// warp_texture_kernel.h.
#include "warp_texture_cpu.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "aniclipart/core/error.h"
#include "parallel.h"
#include "warp_texture_kernel.h"

namespace aniclipart::raster {

namespace {

constexpr int kBandRows = 16;
// The texture gradient sums per-chunk buffers in chunk order: a fixed chunk count keeps it the
// same on every machine, whatever its thread count.
constexpr int64_t kTextureGradChunks = 8;

int band_count(const WarpGrid& g) { return (g.height + kBandRows - 1) / kBandRows; }

// Sets up face t of frame f; false when it is degenerate or misses rows [r0, r1] entirely. The
// pixel ranges come back clamped to the output and the band.
template <typename T>
bool band_triangle(const WarpGrid& g, const T* rest_uv, const int64_t* faces, const T* frame_vertices, int64_t t,
                   int r0, int r1, warp_kernel::Triangle<T>& tri) {
  const T s = static_cast<T>(g.output_scale);
  T p[3][2];
  const T* pp[3];
  const T* tp[3];
  T ymin = 0, ymax = 0;
  for (int k = 0; k < 3; ++k) {
    const int64_t v = faces[t * 3 + k];
    p[k][0] = frame_vertices[v * 2] * s;
    p[k][1] = frame_vertices[v * 2 + 1] * s;
    pp[k] = p[k];
    tp[k] = rest_uv + v * 2;
    ymin = k == 0 ? p[k][1] : std::min(ymin, p[k][1]);
    ymax = k == 0 ? p[k][1] : std::max(ymax, p[k][1]);
  }
  // Rows whose centre y + ½ lies in [ymin, ymax]; cheap rejection before the full setup.
  if (!(ymax >= T(r0) + T(0.5) && ymin <= T(r1) + T(0.5))) return false;
  if (!warp_kernel::setup_triangle(pp, tp, tri)) return false;
  tri.x0 = std::max(tri.x0, 0);
  tri.x1 = std::min(tri.x1, g.width - 1);
  tri.y0 = std::max(tri.y0, r0);
  tri.y1 = std::min(tri.y1, r1);
  return tri.x0 <= tri.x1 && tri.y0 <= tri.y1;
}

}  // namespace

void check_warp_options(const WarpTextureOptions& o) {
  ANICLIPART_CHECK(o.width > 0 && o.height > 0 && o.width <= 16384 && o.height <= 16384,
                   "output size must be in 1..16384 per side, got ", o.width, "x", o.height);
  ANICLIPART_CHECK(std::isfinite(o.output_scale) && o.output_scale > 0, "output_scale must be positive");
  ANICLIPART_CHECK(std::isfinite(o.texture_scale) && o.texture_scale > 0, "texture_scale must be positive");
  ANICLIPART_CHECK(std::isfinite(o.texture_offset_x) && std::isfinite(o.texture_offset_y),
                   "texture offset must be finite");
}

template <typename T>
void warp_texture_forward_cpu(const WarpGrid& g, const T* texture, const T* rest_uv, const int64_t* faces,
                              const T* vertices, T* out, int32_t* ids) {
  const int bands = band_count(g);
  const int64_t pixels = static_cast<int64_t>(g.width) * g.height;
  parallel_for(0, g.frames * bands, 1, [&](int64_t begin, int64_t end) {
    for (int64_t task = begin; task < end; ++task) {
      const int64_t f = task / bands;
      const int r0 = static_cast<int>(task % bands) * kBandRows, r1 = std::min(r0 + kBandRows, g.height) - 1;
      const T* fv = vertices + f * g.vertex_count * 2;
      int32_t* fid = ids + f * pixels;
      T* fo = out + f * pixels * 4;
      std::fill(fid + static_cast<int64_t>(r0) * g.width, fid + static_cast<int64_t>(r1 + 1) * g.width, -1);
      std::fill(fo + static_cast<int64_t>(r0) * g.width * 4, fo + static_cast<int64_t>(r1 + 1) * g.width * 4, T(0));
      warp_kernel::Triangle<T> tri;
      warp_kernel::Taps<T> taps;
      for (int64_t t = 0; t < g.face_count; ++t) {
        if (!band_triangle(g, rest_uv, faces, fv, t, r0, r1, tri)) continue;
        for (int y = tri.y0; y <= tri.y1; ++y)
          for (int x = tri.x0; x <= tri.x1; ++x) {
            const int64_t i = static_cast<int64_t>(y) * g.width + x;
            if (fid[i] >= 0) continue;  // an earlier (lower-index) triangle holds it
            const T cx = T(x) + T(0.5), cy = T(y) + T(0.5);
            if (!warp_kernel::covers(tri, cx, cy)) continue;
            fid[i] = static_cast<int32_t>(t);
            T lambda[3], u, v;
            warp_kernel::interpolate(tri, cx, cy, lambda, u, v);
            warp_kernel::bilinear_taps(u, v, g.tex_width, g.tex_height, taps);
            warp_kernel::sample(texture, taps, fo + i * 4);
          }
      }
    }
  });
}

template <typename T>
void warp_texture_backward_cpu(const WarpGrid& g, const T* texture, const T* rest_uv, const int64_t* faces,
                               const T* vertices, const int32_t* ids, const T* grad_out, T* grad_vertices,
                               T* grad_texture) {
  const int bands = band_count(g);
  const int64_t pixels = static_cast<int64_t>(g.width) * g.height;
  const int64_t nv2 = g.vertex_count * 2;
  // Visits every covered pixel of frame f, rows [r0, r1], with its triangle set up.
  auto visit = [&](int64_t f, int r0, int r1, auto&& body) {
    const T* fv = vertices + f * nv2;
    const int32_t* fid = ids + f * pixels;
    warp_kernel::Triangle<T> tri;
    for (int64_t t = 0; t < g.face_count; ++t) {
      if (!band_triangle(g, rest_uv, faces, fv, t, r0, r1, tri)) continue;
      for (int y = tri.y0; y <= tri.y1; ++y)
        for (int x = tri.x0; x <= tri.x1; ++x) {
          const int64_t i = static_cast<int64_t>(y) * g.width + x;
          if (fid[i] == t) body(t, tri, T(x) + T(0.5), T(y) + T(0.5), grad_out + (f * pixels + i) * 4);
        }
    }
  };
  if (grad_vertices) {
    // One partial gradient per (frame, band), summed in band order: deterministic for any thread count.
    std::vector<T> partial(static_cast<size_t>(g.frames * bands * nv2), T(0));
    parallel_for(0, g.frames * bands, 1, [&](int64_t begin, int64_t end) {
      for (int64_t task = begin; task < end; ++task) {
        const int64_t f = task / bands;
        const int r0 = static_cast<int>(task % bands) * kBandRows, r1 = std::min(r0 + kBandRows, g.height) - 1;
        T* acc = partial.data() + task * nv2;
        warp_kernel::Taps<T> taps;
        visit(f, r0, r1, [&](int64_t t, const warp_kernel::Triangle<T>& tri, T cx, T cy, const T* go) {
          if (go[0] == 0 && go[1] == 0 && go[2] == 0 && go[3] == 0) return;
          T lambda[3], u, v, gu, gv;
          warp_kernel::interpolate(tri, cx, cy, lambda, u, v);
          warp_kernel::bilinear_taps(u, v, g.tex_width, g.tex_height, taps);
          warp_kernel::sample_backward_uv(texture, taps, go, gu, gv);
          T gp[3][2] = {{0, 0}, {0, 0}, {0, 0}};
          warp_kernel::vertex_backward(tri, lambda, gu, gv, gp);
          for (int k = 0; k < 3; ++k) {
            const int64_t vtx = faces[t * 3 + k];
            acc[vtx * 2] += gp[k][0];
            acc[vtx * 2 + 1] += gp[k][1];
          }
        });
      }
    });
    const T s = static_cast<T>(g.output_scale);  // output px per canvas px
    parallel_for(0, g.frames, 1, [&](int64_t begin, int64_t end) {
      for (int64_t f = begin; f < end; ++f) {
        T* dst = grad_vertices + f * nv2;
        std::fill(dst, dst + nv2, T(0));
        for (int b = 0; b < bands; ++b) {
          const T* src = partial.data() + (f * bands + b) * nv2;
          for (int64_t i = 0; i < nv2; ++i) dst[i] += src[i];
        }
        for (int64_t i = 0; i < nv2; ++i) dst[i] *= s;
      }
    });
  }
  if (grad_texture) {
    // Scatter: one texture-sized buffer per chunk of frames, summed in chunk order.
    const int64_t texels4 = static_cast<int64_t>(g.tex_width) * g.tex_height * 4;
    const int64_t chunks = std::max<int64_t>(1, std::min<int64_t>(g.frames, kTextureGradChunks));
    std::vector<T> partial(static_cast<size_t>(chunks * texels4), T(0));
    parallel_for(0, chunks, 1, [&](int64_t begin, int64_t end) {
      for (int64_t c = begin; c < end; ++c) {
        T* acc = partial.data() + c * texels4;
        warp_kernel::Taps<T> taps;
        for (int64_t f = c * g.frames / chunks; f < (c + 1) * g.frames / chunks; ++f)
          visit(f, 0, g.height - 1, [&](int64_t, const warp_kernel::Triangle<T>& tri, T cx, T cy, const T* go) {
            T lambda[3], u, v;
            warp_kernel::interpolate(tri, cx, cy, lambda, u, v);
            warp_kernel::bilinear_taps(u, v, g.tex_width, g.tex_height, taps);
            for (int k = 0; k < 4; ++k) {
              if (taps.index[k] < 0) continue;
              for (int ch = 0; ch < 4; ++ch) acc[taps.index[k] * 4 + ch] += taps.weight[k] * go[ch];
            }
          });
      }
    });
    std::fill(grad_texture, grad_texture + texels4, T(0));
    for (int64_t c = 0; c < chunks; ++c) {
      const T* src = partial.data() + c * texels4;
      for (int64_t i = 0; i < texels4; ++i) grad_texture[i] += src[i];
    }
  }
}

template void warp_texture_forward_cpu<float>(const WarpGrid&, const float*, const float*, const int64_t*,
                                              const float*, float*, int32_t*);
template void warp_texture_forward_cpu<double>(const WarpGrid&, const double*, const double*, const int64_t*,
                                               const double*, double*, int32_t*);
template void warp_texture_backward_cpu<float>(const WarpGrid&, const float*, const float*, const int64_t*,
                                               const float*, const int32_t*, const float*, float*, float*);
template void warp_texture_backward_cpu<double>(const WarpGrid&, const double*, const double*, const int64_t*,
                                                const double*, const int32_t*, const double*, double*, double*);

}  // namespace aniclipart::raster
