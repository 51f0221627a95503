// Per-triangle and per-pixel math of raster::warp_texture on raw numbers only (no tensors, no
// allocation), shared by the CPU driver (warp_texture_cpu.cpp) and the device kernels (warp_device_kernels.h).
// Coordinates: output pixels, x right, y down; texture points in texel units (texel i spans
// [i, i + 1), centre i + ½).
#pragma once

#include <cmath>
#include <cstdint>

#if defined(__CUDACC__)
#define ANICLIPART_WT_HD __host__ __device__
#else
#define ANICLIPART_WT_HD
#endif

namespace aniclipart::raster::warp_kernel {

/// One deformed triangle ready for coverage tests and shading. Vertices are reordered so that the
/// signed area `det` = cross(p1 − p0, p2 − p0) is positive; `corner` maps back to the face's slots.
template <typename T>
struct Triangle {
  T px[3], py[3];   ///< deformed vertices, output px
  T tu[3], tv[3];   ///< texture points of the rest vertices, texels
  int corner[3];    ///< face slot (0..2) of each vertex
  T inv_det;        ///< 1 / det
  T j[4];           ///< ∂(u, v)/∂(x, y) row-major: [du/dx, du/dy, dv/dx, dv/dy]
  int x0, x1, y0, y1;  ///< inclusive pixel ranges whose centres may lie inside (clamped by the caller)
};

/// Sets up triangle (a, b, c) with positions p* (output px) and texture points t*. Returns false for
/// a degenerate (zero-area or non-finite) triangle, which covers no pixel.
template <typename T>
ANICLIPART_WT_HD inline bool setup_triangle(const T* p[3], const T* t[3], Triangle<T>& tri) {
  const T det = (p[1][0] - p[0][0]) * (p[2][1] - p[0][1]) - (p[1][1] - p[0][1]) * (p[2][0] - p[0][0]);
  if (!(std::fabs(det) > T(1e-12)) || !std::isfinite(det)) return false;
  const int order[3] = {0, det > 0 ? 1 : 2, det > 0 ? 2 : 1};
  for (int k = 0; k < 3; ++k) {
    tri.corner[k] = order[k];
    tri.px[k] = p[order[k]][0], tri.py[k] = p[order[k]][1];
    tri.tu[k] = t[order[k]][0], tri.tv[k] = t[order[k]][1];
  }
  const T d = std::fabs(det);
  tri.inv_det = T(1) / d;
  // M = [p1 − p0, p2 − p0]; barycentrics (l1, l2) = M⁻¹ (x − p0); (u, v) = t0 + [t1 − t0, t2 − t0] (l1, l2).
  const T ax = tri.px[1] - tri.px[0], ay = tri.py[1] - tri.py[0];
  const T bx = tri.px[2] - tri.px[0], by = tri.py[2] - tri.py[0];
  const T m00 = by * tri.inv_det, m01 = -bx * tri.inv_det, m10 = -ay * tri.inv_det, m11 = ax * tri.inv_det;
  const T du1 = tri.tu[1] - tri.tu[0], du2 = tri.tu[2] - tri.tu[0];
  const T dv1 = tri.tv[1] - tri.tv[0], dv2 = tri.tv[2] - tri.tv[0];
  tri.j[0] = du1 * m00 + du2 * m10;
  tri.j[1] = du1 * m01 + du2 * m11;
  tri.j[2] = dv1 * m00 + dv2 * m10;
  tri.j[3] = dv1 * m01 + dv2 * m11;
  T xmin = tri.px[0], xmax = tri.px[0], ymin = tri.py[0], ymax = tri.py[0];
  for (int k = 1; k < 3; ++k) {
    xmin = tri.px[k] < xmin ? tri.px[k] : xmin;
    xmax = tri.px[k] > xmax ? tri.px[k] : xmax;
    ymin = tri.py[k] < ymin ? tri.py[k] : ymin;
    ymax = tri.py[k] > ymax ? tri.py[k] : ymax;
  }
  // Pixel x has its centre at x + ½: centres in [xmin, xmax] are x in [ceil(xmin − ½), floor(xmax − ½)].
  const T lim = T(1 << 30);
  auto clampi = [&](T v) { return static_cast<int>(v < -lim ? -lim : (v > lim ? lim : v)); };
  tri.x0 = clampi(std::ceil(xmin - T(0.5)));
  tri.x1 = clampi(std::floor(xmax - T(0.5)));
  tri.y0 = clampi(std::ceil(ymin - T(0.5)));
  tri.y1 = clampi(std::floor(ymax - T(0.5)));
  return true;
}

/// Edge function of edge i → j at (x, y): positive inside a positively oriented triangle.
template <typename T>
ANICLIPART_WT_HD inline T edge_value(const Triangle<T>& tri, int i, int j, T x, T y) {
  return (tri.px[j] - tri.px[i]) * (y - tri.py[i]) - (tri.py[j] - tri.py[i]) * (x - tri.px[i]);
}

/// Top-left rule (y down): an edge owns the points on it when the interior lies to its right (a
/// "left" edge, going up) or below it (a horizontal "top" edge going right). Shared edges are
/// traversed in opposite directions by their two triangles, so exactly one owns them.
template <typename T>
ANICLIPART_WT_HD inline bool edge_owns(const Triangle<T>& tri, int i, int j) {
  const T ex = tri.px[j] - tri.px[i], ey = tri.py[j] - tri.py[i];
  return ey < 0 || (ey == 0 && ex > 0);
}

/// True when the point (x, y) is covered by the triangle under the top-left rule.
template <typename T>
ANICLIPART_WT_HD inline bool covers(const Triangle<T>& tri, T x, T y) {
  const int e[3][2] = {{0, 1}, {1, 2}, {2, 0}};
  for (int k = 0; k < 3; ++k) {
    const T w = edge_value(tri, e[k][0], e[k][1], x, y);
    if (w < 0 || (w == 0 && !edge_owns(tri, e[k][0], e[k][1]))) return false;
  }
  return true;
}

/// Barycentric coordinates (of the reordered vertices) and texture point of (x, y).
template <typename T>
ANICLIPART_WT_HD inline void interpolate(const Triangle<T>& tri, T x, T y, T lambda[3], T& u, T& v) {
  const T ax = tri.px[1] - tri.px[0], ay = tri.py[1] - tri.py[0];
  const T bx = tri.px[2] - tri.px[0], by = tri.py[2] - tri.py[0];
  const T rx = x - tri.px[0], ry = y - tri.py[0];
  lambda[1] = (rx * by - ry * bx) * tri.inv_det;
  lambda[2] = (ax * ry - ay * rx) * tri.inv_det;
  lambda[0] = T(1) - lambda[1] - lambda[2];
  u = lambda[0] * tri.tu[0] + lambda[1] * tri.tu[1] + lambda[2] * tri.tu[2];
  v = lambda[0] * tri.tv[0] + lambda[1] * tri.tv[1] + lambda[2] * tri.tv[2];
}

/// The four bilinear taps of texture point (u, v): texel indices and weights (taps outside the
/// texture get index −1 and count as transparent).
template <typename T>
struct Taps {
  int64_t index[4];  ///< texel offset (row · W + col), or −1
  T weight[4];
  T fx, fy;          ///< fractional position between the taps
};

template <typename T>
ANICLIPART_WT_HD inline void bilinear_taps(T u, T v, int w, int h, Taps<T>& taps) {
  const T sx = u - T(0.5), sy = v - T(0.5);
  const T fx0 = std::floor(sx), fy0 = std::floor(sy);
  taps.fx = sx - fx0;
  taps.fy = sy - fy0;
  // Far outside: every tap is out (also keeps the integer conversion in range).
  const bool far = !(fx0 > T(-2) && fx0 < T(w + 1) && fy0 > T(-2) && fy0 < T(h + 1));
  const int64_t x0 = far ? -8 : static_cast<int64_t>(fx0), y0 = far ? -8 : static_cast<int64_t>(fy0);
  const T wx[2] = {T(1) - taps.fx, taps.fx}, wy[2] = {T(1) - taps.fy, taps.fy};
  for (int k = 0; k < 4; ++k) {
    const int64_t xx = x0 + (k & 1), yy = y0 + (k >> 1);
    const bool in = xx >= 0 && yy >= 0 && xx < w && yy < h;
    taps.index[k] = in ? yy * w + xx : -1;
    taps.weight[k] = wx[k & 1] * wy[k >> 1];
  }
}

/// Bilinear premultiplied sample: out[0..3] = Σ weight · texel.
template <typename T>
ANICLIPART_WT_HD inline void sample(const T* texture, const Taps<T>& taps, T out[4]) {
  for (int c = 0; c < 4; ++c) out[c] = 0;
  for (int k = 0; k < 4; ++k) {
    if (taps.index[k] < 0) continue;
    const T* s = texture + taps.index[k] * 4;
    for (int c = 0; c < 4; ++c) out[c] += taps.weight[k] * s[c];
  }
}

/// ∂L/∂(u, v) of one sample, given ∂L/∂out[0..3].
template <typename T>
ANICLIPART_WT_HD inline void sample_backward_uv(const T* texture, const Taps<T>& taps, const T g[4], T& gu, T& gv) {
  T texel[4][4];
  for (int k = 0; k < 4; ++k)
    for (int c = 0; c < 4; ++c) texel[k][c] = taps.index[k] < 0 ? T(0) : texture[taps.index[k] * 4 + c];
  gu = 0, gv = 0;
  for (int c = 0; c < 4; ++c) {
    // out = (1−fy)((1−fx) t00 + fx t10) + fy((1−fx) t01 + fx t11)
    const T dx = (T(1) - taps.fy) * (texel[1][c] - texel[0][c]) + taps.fy * (texel[3][c] - texel[2][c]);
    const T dy = (T(1) - taps.fx) * (texel[2][c] - texel[0][c]) + taps.fx * (texel[3][c] - texel[1][c]);
    gu += g[c] * dx;
    gv += g[c] * dy;
  }
}

/// ∂L/∂(deformed vertex positions) of one pixel, given ∂L/∂(u, v) at its centre: the pixel's
/// barycentrics λ move with the vertices (∂λ_i/∂p_k = −λ_k ∇λ_i), so ∂(u, v)/∂p_k = −λ_k J and
/// ∂L/∂p_k = −λ_k Jᵀ ∂L/∂(u, v). Adds into grad[corner slot][0..1].
template <typename T>
ANICLIPART_WT_HD inline void vertex_backward(const Triangle<T>& tri, const T lambda[3], T gu, T gv, T grad[3][2]) {
  const T gx = tri.j[0] * gu + tri.j[2] * gv, gy = tri.j[1] * gu + tri.j[3] * gv;
  for (int k = 0; k < 3; ++k) {
    grad[tri.corner[k]][0] -= lambda[k] * gx;
    grad[tri.corner[k]][1] -= lambda[k] * gy;
  }
}

}  // namespace aniclipart::raster::warp_kernel
