// Internal: the per-edge part of ARAP step 2 (rotation fit, normalisation, target edge vectors) and
// its adjoint, as plain loops over raw pointers (CPU). The tensor-op version in arap_solve.cpp
// computes the same thing on any device; tests compare the two.
#pragma once

#include <cmath>
#include <cstdint>

namespace aniclipart::deform::detail {

/// Sizes and constant per-edge data (ARAPData's tensors, contiguous, float64 / int64).
struct EdgeKernelArgs {
  int64_t frames = 0, edges = 0, vertices = 0;
  const int64_t* neighbours = nullptr;  ///< [E, 4]
  const int64_t* ends = nullptr;        ///< [E, 2] (i, j)
  const double* fit = nullptr;          ///< [E, 2, 8]
  const double* rest = nullptr;         ///< [E, 2] rest edge vectors
  double min_norm = 1e-12;
};

/// One frame f. v1: [Fr, V, 2] step-1 positions. Accumulates the edge terms A2ᵀt into
/// rhs [V, Fr, 2]; writes the unit fit direction dir [Fr, E, 2] and its guarded norm [Fr, E].
inline void edge_forward_frame(const EdgeKernelArgs& a, int64_t f, const double* v1, double* rhs, double* dir,
                               double* norm) {
  const double* v = v1 + f * a.vertices * 2;
  for (int64_t e = 0; e < a.edges; ++e) {
    const int64_t* nb = a.neighbours + 4 * e;
    const double* g = a.fit + 16 * e;
    double c = 0, s = 0;
    for (int k = 0; k < 4; ++k) {
      const double x = v[2 * nb[k]], y = v[2 * nb[k] + 1];
      c += g[2 * k] * x + g[2 * k + 1] * y;
      s += g[8 + 2 * k] * x + g[8 + 2 * k + 1] * y;
    }
    const double n = std::max(std::sqrt(c * c + s * s), a.min_norm);
    c /= n, s /= n;
    const int64_t fe = f * a.edges + e;
    dir[2 * fe] = c, dir[2 * fe + 1] = s, norm[fe] = n;
    const double ex = a.rest[2 * e], ey = a.rest[2 * e + 1];
    const double tx = c * ex + s * ey, ty = c * ey - s * ex;  // R e, R = [[c, s], [−s, c]]
    double* ri = rhs + (a.ends[2 * e] * a.frames + f) * 2;
    double* rj = rhs + (a.ends[2 * e + 1] * a.frames + f) * 2;
    ri[0] -= tx, ri[1] -= ty;
    rj[0] += tx, rj[1] += ty;
  }
}

/// Adjoint of edge_forward_frame for frame f: lam [V, Fr, 2] = (A2ᵀA2)⁻¹ · dL/dv''. Accumulates
/// dL/dv1 into gv1 [Fr, V, 2].
inline void edge_backward_frame(const EdgeKernelArgs& a, int64_t f, const double* lam, const double* dir,
                                const double* norm, double* gv1) {
  double* gv = gv1 + f * a.vertices * 2;
  for (int64_t e = 0; e < a.edges; ++e) {
    const double* li = lam + (a.ends[2 * e] * a.frames + f) * 2;
    const double* lj = lam + (a.ends[2 * e + 1] * a.frames + f) * 2;
    const double dtx = lj[0] - li[0], dty = lj[1] - li[1];
    const double ex = a.rest[2 * e], ey = a.rest[2 * e + 1];
    const double gc = dtx * ex + dty * ey, gs = dtx * ey - dty * ex;  // d/d(ĉ, ŝ)
    const int64_t fe = f * a.edges + e;
    const double c = dir[2 * fe], s = dir[2 * fe + 1], n = norm[fe];
    const double proj = c * gc + s * gs;
    const double ga_c = (gc - c * proj) / n, ga_s = (gs - s * proj) / n;  // (I − â âᵀ) g / |a|
    const int64_t* nb = a.neighbours + 4 * e;
    const double* g = a.fit + 16 * e;
    for (int k = 0; k < 4; ++k) {
      gv[2 * nb[k]] += ga_c * g[2 * k] + ga_s * g[8 + 2 * k];
      gv[2 * nb[k] + 1] += ga_c * g[2 * k + 1] + ga_s * g[8 + 2 * k + 1];
    }
  }
}

}  // namespace aniclipart::deform::detail
