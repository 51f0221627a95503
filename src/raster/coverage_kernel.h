// Exact box-filter coverage by signed-area accumulation (rendering-and-geometry.md §1.8 B).
// Framework-free math shared by the CPU kernels and the device ones (device_kernels.h): plain pointers.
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

/// How cover is added into a grid cell: a plain `+=` (one thread per grid: the CPU kernels) or an
/// atomic add (many edges of one grid at once: the CUDA kernels).
struct PlainAdd {
  template <typename T>
  ANICLIPART_HD static void add(T* p, T v) { *p += v; }
};
struct AtomicAdd {
  template <typename T>
  ANICLIPART_HD static void add(T* p, T v) {
#ifdef __CUDA_ARCH__
    atomicAdd(p, v);
#else
    *p += v;
#endif
  }
};

/// Bbox-local accumulation buffer: `acc` holds h rows of (w + 1) values (one carry column).
template <typename T>
struct CoverageGrid {
  T* acc;
  int x0, y0, w, h;
};

template <typename T, typename Add = PlainAdd>
ANICLIPART_HD inline void add_cell(T* row, int w, int cx, T dy, T f) {
  if (cx < 0) {
    Add::add(row, dy);
  } else if (cx < w) {
    Add::add(row + cx, dy * (T(1) - f));
    Add::add(row + cx + 1, dy * f);
  }
}

/// Adds one row piece from x = xa to x = xb (grid-local), of signed height dy, to `row`.
template <typename T, typename Add = PlainAdd>
ANICLIPART_HD inline void accumulate_row_piece(T* row, int w, T xa, T xb, T dy) {
  const T xl = xa < xb ? xa : xb, xr = xa < xb ? xb : xa;
  if (xl >= T(w)) return;
  const T span = xr - xl;
  const T cl = std::floor(xl);
  if (span <= T(0) || std::floor(xr) == cl || span < T(1e-9)) {
    const T xm = (xa + xb) * T(0.5);
    const T c = std::floor(xm);
    add_cell<T, Add>(row, w, static_cast<int>(c < T(-1) ? T(-1) : c), dy, xm - c);
    return;
  }
  const T inv = dy / span;
  T start = xl;
  if (start < T(0)) {  // the part left of the grid covers cell 0 entirely
    const T end = xr < T(0) ? xr : T(0);
    Add::add(row, (end - start) * inv);
    start = end;
    if (start >= xr) return;
  }
  int c = static_cast<int>(std::floor(start));
  while (start < xr && c < w) {
    const T end = std::min(xr, T(c + 1));
    if (end > start) add_cell<T, Add>(row, w, c, (end - start) * inv, (start + end) * T(0.5) - T(c));
    start = end;
    ++c;
  }
}

/// Accumulates the edge a→b (absolute pixel coordinates) into the grid.
template <typename T, typename Add = PlainAdd>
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
    accumulate_row_piece<T, Add>(g.acc + static_cast<long>(r) * (g.w + 1), g.w, xa, xb, dir * (yb - ya));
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

/// Coverage α = coverage_from_winding(W̄) and its slope dα/dW̄, for the layer's fill rule.
template <typename T>
ANICLIPART_HD inline void coverage_and_slope(T wbar, bool evenodd, T& alpha, T& slope) {
  alpha = coverage_from_winding(wbar, evenodd);
  const T sgn = wbar < T(0) ? T(-1) : T(1);
  if (evenodd)
    slope = (std::fmod(wbar * sgn, T(2)) > T(1) ? T(-1) : T(1)) * sgn;
  else
    slope = wbar * sgn <= T(1) ? sgn : T(0);  // at exactly 1, the one-sided slope from inside (an edge on
                                              // the pixel's border still moves its coverage)
}

/// Prefix sum of one accumulated row in place: afterwards row[c] is W̄ of pixel (x0 + c, y0 + r).
template <typename T>
ANICLIPART_HD inline void winding_prefix_sum(T* row, int w) {
  T s = T(0);
  for (int c = 0; c < w; ++c) row[c] = (s += row[c]);
}

/// Turns one accumulated row into coverage in place: prefix sum, then the fill rule; afterwards
/// row[c] is the coverage of pixel (x0 + c, y0 + r), in [0, 1].
template <typename T>
ANICLIPART_HD inline void resolve_row(T* row, int w, bool evenodd) {
  winding_prefix_sum(row, w);
  for (int c = 0; c < w; ++c) row[c] = coverage_from_winding(row[c], evenodd);
}

}  // namespace aniclipart::raster

namespace aniclipart::raster {

/// Calls visit(cx, row, s0, s1) for every grid cell the edge a→b (absolute pixel coordinates)
/// passes through, with [s0, s1] ⊂ [0, 1] the edge's parameter interval inside that cell. Pieces
/// outside the grid (left, right, above, below) are not visited: moving them does not change the
/// coverage of any cell (left of the grid the cover is clamped, elsewhere it is dropped).
/// Horizontal edges are visited too (their motion changes the area even though they add no cover).
template <typename T, typename Visit>
ANICLIPART_HD inline void walk_edge_cells(const CoverageGrid<T>& g, T ax, T ay, T bx, T by, Visit&& visit,
                                          int shift_x = 0, int shift_y = 0) {
  ax -= T(g.x0);
  bx -= T(g.x0);
  ay -= T(g.y0);
  by -= T(g.y0);
  const T dx = bx - ax, dy = by - ay;
  // Parameter range inside the grid box [0, w] × [0, h].
  T s_lo = T(0), s_hi = T(1);
  auto clip = [&](T p0, T d, T lo, T hi) {
    if (d == T(0)) {
      if (p0 < lo || p0 > hi) s_hi = T(-1);
      return;
    }
    T t0 = (lo - p0) / d, t1 = (hi - p0) / d;
    if (t0 > t1) { T t = t0; t0 = t1; t1 = t; }
    if (t0 > s_lo) s_lo = t0;
    if (t1 < s_hi) s_hi = t1;
  };
  clip(ax, dx, T(0), T(g.w));
  clip(ay, dy, T(0), T(g.h));
  if (!(s_hi > s_lo)) return;
  // Walk the crossings of integer x and y lines in increasing s.
  const T inv_dx = dx != T(0) ? T(1) / dx : T(0), inv_dy = dy != T(0) ? T(1) / dy : T(0);
  const int step_x = dx > T(0) ? 1 : -1, step_y = dy > T(0) ? 1 : -1;
  T s = s_lo;
  const T xs = ax + dx * s, ys = ay + dy * s;
  // Next integer line strictly beyond the start in the direction of travel.
  T next_x = dx > T(0) ? std::floor(xs) + T(1) : std::ceil(xs) - T(1);
  T next_y = dy > T(0) ? std::floor(ys) + T(1) : std::ceil(ys) - T(1);
  int guard = 0;
  while (s < s_hi && guard++ < (1 << 22)) {
    const T sx = dx != T(0) ? (next_x - ax) * inv_dx : T(2);
    const T sy = dy != T(0) ? (next_y - ay) * inv_dy : T(2);
    T s_next = sx < sy ? sx : sy;
    if (s_next > s_hi) s_next = s_hi;
    if (s_next > s) {
      const T sm = (s + s_next) * T(0.5);
      const int cx = static_cast<int>(std::floor(ax + dx * sm)) + shift_x;
      const int cy = static_cast<int>(std::floor(ay + dy * sm)) + shift_y;
      if (cx >= 0 && cx < g.w && cy >= 0 && cy < g.h) visit(cx, cy, s, s_next);
    }
    if (sx <= sy) next_x += T(step_x);
    if (sy <= sx) next_y += T(step_y);
    s = s_next;
  }
}


/// The exact boundary derivative of one polygon edge a→b (absolute pixel coordinates): given
/// ∂L/∂W̄ per grid cell (`gw`, laid out like the grid's acc: h rows of w + 1), adds ∂L/∂a into
/// grad[0..1] and ∂L/∂b into grad[2..3]. W̄ grows to the right of a downward edge; moving the edge
/// along ν = (d_y, −d_x) shrinks it, linearly in the edge parameter s between the two ends.
template <typename T>
ANICLIPART_HD inline void edge_vertex_gradients(const CoverageGrid<T>& g, const T* gw, double ax, double ay,
                                                double bx, double by, double grad[4]) {
  const double nx = -(by - ay), ny = (bx - ax);
  auto walk = [&](int shift_x, int shift_y, double& ga, double& gb) {
    ga = gb = 0;
    walk_edge_cells<T>(
        g, T(ax), T(ay), T(bx), T(by),
        [&](int cx, int cy, T s0, T s1) {
          const double gq = static_cast<double>(gw[static_cast<long>(cy) * (g.w + 1) + cx]);
          if (gq == 0) return;
          const double q1 = 0.5 * (double(s1) * s1 - double(s0) * s0);
          ga += gq * ((double(s1) - s0) - q1);
          gb += gq * q1;
        },
        shift_x, shift_y);
  };
  double ga, gb;
  walk(0, 0, ga, gb);
  // An axis-aligned edge exactly on a grid line borders two cells; the walk visits the one after the line.
  // The derivative there is one-sided: take it from the covered cell (the other has no coverage to change
  // from, or its slope is zero), so that edges at whole-pixel positions still get their gradient.
  const bool on_x = ax == bx && ax == std::floor(ax), on_y = ay == by && ay == std::floor(ay);
  if (on_x || on_y) {
    double ga2, gb2;
    walk(on_x ? -1 : 0, on_y ? -1 : 0, ga2, gb2);
    if (ga == 0 && gb == 0) ga = ga2, gb = gb2;
    else if (ga2 != 0 || gb2 != 0) ga = 0.5 * (ga + ga2), gb = 0.5 * (gb + gb2);
  }
  grad[0] += ga * nx, grad[1] += ga * ny;
  grad[2] += gb * nx, grad[3] += gb * ny;
}

}  // namespace aniclipart::raster
