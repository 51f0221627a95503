// raster::warp_texture's data-parallel kernels for all frames at once: plain data and
// __host__ __device__ functors over the per-triangle and per-pixel math of warp_texture_kernel.h (the
// CPU kernels' own). The CUDA backend launches them on the GPU, the host backend in a loop (tests).
//
//   forward:  FillIds (per pixel) → CoverTriangles (per frame × triangle: atomic min of the triangle
//             index into every pixel whose centre it covers, so the lowest index wins as on the CPU)
//             → ShadePixels (per pixel: interpolate, bilinear sample; −1 where no triangle)
//   backward: BackwardPixels (per pixel: ∂L/∂(u, v) → ∂L/∂vertices, and ∂L/∂texels, atomic adds)
#pragma once

#include <cstdint>

#include "coverage_kernel.h"  // AtomicAdd
#include "warp_texture_kernel.h"

namespace aniclipart::raster::device {

/// No triangle yet (before ShadePixels turns it into −1).
constexpr int32_t kNoTriangle = 0x7fffffff;

/// Every pointer the warp kernels read, in the backend's memory. Shapes as warp_texture_cpu.h.
template <typename T>
struct WarpBatch {
  int width = 0, height = 0, tex_width = 0, tex_height = 0;
  T output_scale = 1;               ///< output px per canvas px
  int64_t vertex_count = 0, face_count = 0, frames = 0;
  const T* texture = nullptr;       ///< [Ht, Wt, 4] premultiplied
  const T* rest_uv = nullptr;       ///< [V, 2] texels
  const int64_t* faces = nullptr;   ///< [T, 3]
  const T* vertices = nullptr;      ///< [F, V, 2] canvas px
};

/// Triangle t of frame f in output pixels, its pixel box clamped to the output; false when it is
/// degenerate or off the output.
template <typename T>
ANICLIPART_HD inline bool frame_triangle(const WarpBatch<T>& b, int64_t f, int64_t t, warp_kernel::Triangle<T>& tri) {
  T p[3][2];
  const T* pp[3];
  const T* tp[3];
  const T* fv = b.vertices + f * b.vertex_count * 2;
  for (int k = 0; k < 3; ++k) {
    const int64_t v = b.faces[t * 3 + k];
    p[k][0] = fv[v * 2] * b.output_scale;
    p[k][1] = fv[v * 2 + 1] * b.output_scale;
    pp[k] = p[k];
    tp[k] = b.rest_uv + v * 2;
  }
  if (!warp_kernel::setup_triangle(pp, tp, tri)) return false;
  tri.x0 = tri.x0 < 0 ? 0 : tri.x0;
  tri.y0 = tri.y0 < 0 ? 0 : tri.y0;
  tri.x1 = tri.x1 > b.width - 1 ? b.width - 1 : tri.x1;
  tri.y1 = tri.y1 > b.height - 1 ? b.height - 1 : tri.y1;
  return tri.x0 <= tri.x1 && tri.y0 <= tri.y1;
}

ANICLIPART_HD inline void atomic_min(int32_t* p, int32_t v) {
#ifdef __CUDA_ARCH__
  atomicMin(p, v);
#else
  if (v < *p) *p = v;
#endif
}

/// Index: one output pixel of [F, H, W]. Marks it as not covered yet.
struct WarpFillIds {
  int32_t* ids = nullptr;
  ANICLIPART_HD void operator()(int64_t i) const { ids[i] = kNoTriangle; }
};

/// Index: one (frame, triangle). Claims the pixels whose centres it covers (top-left rule) unless a
/// lower-index triangle does.
template <typename T>
struct WarpCoverTriangles {
  WarpBatch<T> b;
  int32_t* ids = nullptr;
  ANICLIPART_HD void operator()(int64_t i) const {
    const int64_t f = i / b.face_count, t = i % b.face_count;
    warp_kernel::Triangle<T> tri;
    if (!frame_triangle(b, f, t, tri)) return;
    int32_t* fid = ids + f * b.width * static_cast<int64_t>(b.height);
    for (int y = tri.y0; y <= tri.y1; ++y)
      for (int x = tri.x0; x <= tri.x1; ++x)
        if (warp_kernel::covers(tri, T(x) + T(0.5), T(y) + T(0.5)))
          atomic_min(fid + static_cast<int64_t>(y) * b.width + x, static_cast<int32_t>(t));
  }
};

/// Index: one output pixel. Samples the texture through its triangle into out [F, H, W, 4]; ids
/// ends as the triangle index, or −1 for none.
template <typename T>
struct WarpShadePixels {
  WarpBatch<T> b;
  int32_t* ids = nullptr;
  T* out = nullptr;
  ANICLIPART_HD void operator()(int64_t i) const {
    const int64_t plane = b.width * static_cast<int64_t>(b.height);
    const int64_t f = i / plane, pix = i % plane;
    const int32_t t = ids[i];
    T* o = out + 4 * i;
    warp_kernel::Triangle<T> tri;
    if (t == kNoTriangle || !frame_triangle(b, f, t, tri)) {  // (a covering triangle always sets up)
      ids[i] = -1;
      for (int c = 0; c < 4; ++c) o[c] = T(0);
      return;
    }
    const T cx = T(pix % b.width) + T(0.5), cy = T(pix / b.width) + T(0.5);
    T lambda[3], u, v;
    warp_kernel::interpolate(tri, cx, cy, lambda, u, v);
    warp_kernel::Taps<T> taps;
    warp_kernel::bilinear_taps(u, v, b.tex_width, b.tex_height, taps);
    warp_kernel::sample(b.texture, taps, o);
  }
};

/// Index: one output pixel. Adds its ∂L/∂vertices into grad_vertices [F, V, 2] (canvas px) and its
/// ∂L/∂texels into grad_texture [Ht, Wt, 4] (atomically; either may be null).
template <typename T>
struct WarpBackwardPixels {
  WarpBatch<T> b;
  const int32_t* ids = nullptr;
  const T* grad_out = nullptr;   ///< [F, H, W, 4]
  T* grad_vertices = nullptr;
  T* grad_texture = nullptr;
  ANICLIPART_HD void operator()(int64_t i) const {
    const int32_t t = ids[i];
    if (t < 0) return;
    const T* go = grad_out + 4 * i;
    const int64_t plane = b.width * static_cast<int64_t>(b.height);
    const int64_t f = i / plane, pix = i % plane;
    warp_kernel::Triangle<T> tri;
    if (!frame_triangle(b, f, t, tri)) return;
    const T cx = T(pix % b.width) + T(0.5), cy = T(pix / b.width) + T(0.5);
    T lambda[3], u, v;
    warp_kernel::interpolate(tri, cx, cy, lambda, u, v);
    warp_kernel::Taps<T> taps;
    warp_kernel::bilinear_taps(u, v, b.tex_width, b.tex_height, taps);
    if (grad_vertices && !(go[0] == 0 && go[1] == 0 && go[2] == 0 && go[3] == 0)) {
      T gu, gv;
      warp_kernel::sample_backward_uv(b.texture, taps, go, gu, gv);
      T gp[3][2] = {{0, 0}, {0, 0}, {0, 0}};
      warp_kernel::vertex_backward(tri, lambda, gu, gv, gp);
      T* fg = grad_vertices + f * b.vertex_count * 2;
      for (int k = 0; k < 3; ++k) {
        const int64_t vtx = b.faces[static_cast<int64_t>(t) * 3 + k];
        AtomicAdd::add(fg + vtx * 2, gp[k][0] * b.output_scale);
        AtomicAdd::add(fg + vtx * 2 + 1, gp[k][1] * b.output_scale);
      }
    }
    if (grad_texture) {
      for (int k = 0; k < 4; ++k) {
        if (taps.index[k] < 0) continue;
        for (int ch = 0; ch < 4; ++ch) AtomicAdd::add(grad_texture + taps.index[k] * 4 + ch, taps.weight[k] * go[ch]);
      }
    }
  }
};

/// Forward on a backend (device_pipeline.h's Backend): ids [F, H, W] and out [F, H, W, 4] in its memory.
template <class B, typename T>
void warp_forward(B& be, const WarpBatch<T>& b, int32_t* ids, T* out) {
  const int64_t pixels = b.frames * b.width * static_cast<int64_t>(b.height);
  be.launch(pixels, WarpFillIds{ids});
  be.launch(b.frames * b.face_count, WarpCoverTriangles<T>{b, ids});
  be.launch(pixels, WarpShadePixels<T>{b, ids, out});
}

/// Backward on a backend: adds into grad_vertices / grad_texture (zeroed by the caller; either null).
template <class B, typename T>
void warp_backward(B& be, const WarpBatch<T>& b, const int32_t* ids, const T* grad_out, T* grad_vertices,
                   T* grad_texture) {
  const int64_t pixels = b.frames * b.width * static_cast<int64_t>(b.height);
  be.launch(pixels, WarpBackwardPixels<T>{b, ids, grad_out, grad_vertices, grad_texture});
}

}  // namespace aniclipart::raster::device
