// Exact box-filter coverage by signed-area accumulation (rendering-and-geometry.md §1.8 B).
// Framework-free math shared by the CPU kernels (and later the CUDA ones): plain pointers, no tensors.
//
// A CoverageGrid covers the pixels [x0, x0+w) × [y0, y0+h). For every edge a→b each row piece is
// split at integer x; a piece inside cell cx with signed height Δy and mean in-cell offset f adds
// Δy·(1−f) to acc[cx] and Δy·f to acc[cx+1]. The prefix sum along a row is then the winding number
// integrated over each pixel, W̄; nonzero coverage is min(1, |W̄|), evenodd 1 − |1 − (|W̄| mod 2)|.
#pragma once

#include <algorithm>
#include <cmath>

#ifdef __CUDACC__
#define ANICLIPART_HD __host__ __device__
#else
#define ANICLIPART_HD
#endif

namespace aniclipart::raster {

/// Bbox-local accumulation buffer: `acc` holds h rows of (w + 1) values (one carry column).
template <typename T>
struct CoverageGrid {
  T* acc;
  int x0, y0, w, h;
};

template <typename T>
ANICLIPART_HD inline void add_cell(T* row, int w, int cx, T dy, T f) {
  if (cx < 0) {
    row[0] += dy;
  } else if (cx < w) {
    row[cx] += dy * (T(1) - f);
    row[cx + 1] += dy * f;
  }
}

/// Adds one row piece from x = xa to x = xb (grid-local), of signed height dy, to `row`.
template <typename T>
ANICLIPART_HD inline void accumulate_row_piece(T* row, int w, T xa, T xb, T dy) {
  const T xl = xa < xb ? xa : xb, xr = xa < xb ? xb : xa;
  if (xl >= T(w)) return;
  const T span = xr - xl;
  const T cl = std::floor(xl);
  if (span <= T(0) || std::floor(xr) == cl || span < T(1e-9)) {
    const T xm = (xa + xb) * T(0.5);
    const T c = std::floor(xm);
    add_cell(row, w, static_cast<int>(c < T(-1) ? T(-1) : c), dy, xm - c);
    return;
  }
  const T inv = dy / span;
  T start = xl;
  if (start < T(0)) {  // the part left of the grid covers cell 0 entirely
    const T end = xr < T(0) ? xr : T(0);
    row[0] += (end - start) * inv;
    start = end;
    if (start >= xr) return;
  }
  int c = static_cast<int>(std::floor(start));
  while (start < xr && c < w) {
    const T end = std::min(xr, T(c + 1));
    if (end > start) add_cell(row, w, c, (end - start) * inv, (start + end) * T(0.5) - T(c));
    start = end;
    ++c;
  }
}

/// Accumulates the edge a→b (absolute pixel coordinates) into the grid.
template <typename T>
ANICLIPART_HD inline void accumulate_edge(const CoverageGrid<T>& g, T ax, T ay, T bx, T by) {
  ax -= T(g.x0);
  bx -= T(g.x0);
  ay -= T(g.y0);
  by -= T(g.y0);
  if (ay == by) return;
  T dir = T(1);
  if (ay > by) {
    T t = ax; ax = bx; bx = t;
    t = ay; ay = by; by = t;
    dir = T(-1);
  }
  const T ys = ay > T(0) ? ay : T(0);
  const T ye = by < T(g.h) ? by : T(g.h);
  if (!(ys < ye)) return;
  const T dxdy = (bx - ax) / (by - ay);
  const int r0 = static_cast<int>(std::floor(ys));
  const int r1 = std::min(g.h - 1, static_cast<int>(std::ceil(ye)) - 1);
  for (int r = r0; r <= r1; ++r) {
    const T ya = std::max(ys, T(r)), yb = std::min(ye, T(r + 1));
    if (!(yb > ya)) continue;
    const T xa = ax + (ya - ay) * dxdy, xb = ax + (yb - ay) * dxdy;
    accumulate_row_piece(g.acc + static_cast<long>(r) * (g.w + 1), g.w, xa, xb, dir * (yb - ya));
  }
}

/// Coverage of a pixel from its integrated winding number.
template <typename T>
ANICLIPART_HD inline T coverage_from_winding(T wbar, bool evenodd) {
  T a = wbar < T(0) ? -wbar : wbar;
  if (evenodd) {
    a = std::fmod(a, T(2));
    a = T(1) - (a > T(1) ? a - T(1) : T(1) - a);
    return a;
  }
  return a < T(1) ? a : T(1);
}

/// Turns the accumulated rows into coverage in place: prefix sum, then the fill rule. After this,
/// acc[r * (w + 1) + c] is the coverage of pixel (x0 + c, y0 + r), in [0, 1].
template <typename T>
ANICLIPART_HD inline void resolve_row(T* row, int w, bool evenodd) {
  T s = T(0);
  for (int c = 0; c < w; ++c) {
    s += row[c];
    row[c] = coverage_from_winding(s, evenodd);
  }
}

}  // namespace aniclipart::raster
