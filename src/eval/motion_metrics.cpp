// The paper's vector metrics: Bézier arc length, Hausdorff distance between frames, discrete
// curvature change.
#include "aniclipart/eval/motion_metrics.h"

#include <ATen/ATen.h>
#include <ATen/Parallel.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "aniclipart/core/error.h"

namespace aniclipart::eval {
namespace {

at::Tensor as_cpu_double(const at::Tensor& t) { return t.detach().to(at::kCPU, at::kDouble).contiguous(); }

void check_points(const at::Tensor& t, const char* name) {
  ANICLIPART_CHECK(t.defined() && t.dim() == 3 && t.size(2) == 2 && t.size(0) >= 1 && t.size(1) >= 1 &&
                       at::isFloatingType(t.scalar_type()),
                   name, " must be a floating tensor of shape [F >= 1, N >= 1, 2], got ",
                   t.defined() ? t.sizes() : at::IntArrayRef{});
}

// Derivative speed |B'(t)| of one Bézier curve with n+1 control points (x, y interleaved).
double speed(const double* c, int n, double t) {
  // B'(t) = n Σ_{i<n} C(n−1, i) t^i (1−t)^{n−1−i} (c_{i+1} − c_i)
  double dx = 0, dy = 0, binom = 1;
  for (int i = 0; i < n; ++i) {
    const double w = binom * std::pow(t, i) * std::pow(1 - t, n - 1 - i);
    dx += w * (c[2 * (i + 1)] - c[2 * i]);
    dy += w * (c[2 * (i + 1) + 1] - c[2 * i + 1]);
    binom = binom * (n - 1 - i) / (i + 1);
  }
  return n * std::hypot(dx, dy);
}

// 5-point Gauss–Legendre on [a, b].
double gauss5(const double* c, int n, double a, double b) {
  static const double x[5] = {-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831, 0.9061798459386640};
  static const double w[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889, 0.4786286704993665,
                              0.2369268850561891};
  const double h = 0.5 * (b - a), m = 0.5 * (a + b);
  double s = 0;
  for (int i = 0; i < 5; ++i) s += w[i] * speed(c, n, m + h * x[i]);
  return s * h;
}

double arc_length(const double* c, int n, double a, double b, double whole, int depth) {
  const double m = 0.5 * (a + b);
  const double left = gauss5(c, n, a, m), right = gauss5(c, n, m, b);
  if (depth >= 30 || std::abs(left + right - whole) <= 1e-12 * std::max(1.0, whole)) return left + right;
  return arc_length(c, n, a, m, left, depth + 1) + arc_length(c, n, m, b, right, depth + 1);
}

}  // namespace

double motion_vibrancy_bezier(const at::Tensor& control_points) {
  ANICLIPART_CHECK(control_points.defined() && control_points.dim() == 3 && control_points.size(0) >= 1 &&
                       control_points.size(1) >= 2 && control_points.size(2) == 2,
                   "control_points must have shape [K >= 1, n+1 >= 2, 2], got ",
                   control_points.defined() ? control_points.sizes() : at::IntArrayRef{});
  const at::Tensor c = as_cpu_double(control_points);
  const int n = static_cast<int>(c.size(1)) - 1;
  double total = 0;
  for (int64_t k = 0; k < c.size(0); ++k) {
    const double* p = c.data_ptr<double>() + k * (n + 1) * 2;
    total += arc_length(p, n, 0, 1, gauss5(p, n, 0, 1), 0);
  }
  return total / static_cast<double>(c.size(0));
}

double motion_vibrancy_polyline(const at::Tensor& keypoints) {
  check_points(keypoints, "keypoints");
  const at::Tensor k = as_cpu_double(keypoints);
  if (k.size(0) < 2) return 0;
  const at::Tensor seg = (k.narrow(0, 1, k.size(0) - 1) - k.narrow(0, 0, k.size(0) - 1)).norm(2, {2});  // [F−1, K]
  return seg.sum(0).mean().item<double>();
}

double temporal_consistency(const at::Tensor& points) {
  check_points(points, "points");
  const at::Tensor p = as_cpu_double(points);
  const int64_t f = p.size(0), n = p.size(1);
  if (f < 2) return 0;
  std::vector<double> per_pair(f - 1, 0);
  const double* d = p.data_ptr<double>();
  at::parallel_for(0, f - 1, 1, [&](int64_t begin, int64_t end) {
    for (int64_t t = begin; t < end; ++t) {
      const double* a = d + t * n * 2;
      const double* b = d + (t + 1) * n * 2;
      auto directed = [n](const double* from, const double* to) {
        double worst = 0;
        for (int64_t i = 0; i < n; ++i) {
          double best = std::numeric_limits<double>::infinity();
          for (int64_t j = 0; j < n && best > worst; ++j) {
            const double dx = from[2 * i] - to[2 * j], dy = from[2 * i + 1] - to[2 * j + 1];
            best = std::min(best, dx * dx + dy * dy);
          }
          worst = std::max(worst, best);  // early exit above: best ≤ worst cannot raise the max
        }
        return std::sqrt(worst);
      };
      per_pair[t] = std::max(directed(a, b), directed(b, a));
    }
  });
  double s = 0;
  for (double v : per_pair) s += v;
  return s / static_cast<double>(f - 1);
}

at::Tensor discrete_curvature(const at::Tensor& points, const std::vector<PointRun>& runs) {
  ANICLIPART_CHECK(points.defined() && points.dim() == 2 && points.size(1) == 2, "points must have shape [P, 2], got ",
                   points.defined() ? points.sizes() : at::IntArrayRef{});
  const at::Tensor p = as_cpu_double(points);
  const int64_t np = p.size(0);
  const double* d = p.data_ptr<double>();
  at::Tensor out = at::full({np}, std::numeric_limits<double>::quiet_NaN(), at::kDouble);
  double* k = out.data_ptr<double>();
  for (const PointRun& r : runs) {
    ANICLIPART_CHECK(r.first >= 0 && r.count >= 0 && r.first + r.count <= np, "run [", r.first, ", ",
                     r.first + r.count, ") is outside the ", np, " points");
    int64_t count = r.count;
    if (r.closed && count >= 2 && d[2 * r.first] == d[2 * (r.first + count - 1)] &&
        d[2 * r.first + 1] == d[2 * (r.first + count - 1) + 1])
      --count;  // the closing point repeats the first
    if (count < 3) continue;
    for (int64_t i = 0; i < count; ++i) {
      if (!r.closed && (i == 0 || i == count - 1)) continue;
      const int64_t prev = r.first + (i + count - 1) % count, cur = r.first + i, next = r.first + (i + 1) % count;
      const double ax = d[2 * cur] - d[2 * prev], ay = d[2 * cur + 1] - d[2 * prev + 1];
      const double bx = d[2 * next] - d[2 * cur], by = d[2 * next + 1] - d[2 * cur + 1];
      const double la = std::hypot(ax, ay), lb = std::hypot(bx, by);
      if (la < 1e-12 || lb < 1e-12) continue;
      const double theta = std::atan2(std::abs(ax * by - ay * bx), ax * bx + ay * by);
      k[cur] = theta / (la + lb);
    }
  }
  return out;
}

double geometric_deviation(const at::Tensor& points, const std::vector<PointRun>& runs) {
  check_points(points, "points");
  const at::Tensor p = as_cpu_double(points);
  if (p.size(0) < 2) return 0;
  const at::Tensor k0 = discrete_curvature(p[0], runs);
  const at::Tensor valid = at::isfinite(k0);
  const int64_t l = valid.sum().item<int64_t>();
  if (l == 0) return 0;
  double total = 0;
  for (int64_t t = 1; t < p.size(0); ++t) {
    // A point whose neighbours collapse in frame t has no curvature there: counts as κ_t = 0.
    const at::Tensor kt = at::nan_to_num(discrete_curvature(p[t], runs), 0.0);
    total += (k0 - kt).abs().masked_select(valid).sum().item<double>();
  }
  return total / static_cast<double>((p.size(0) - 1) * l);
}

}  // namespace aniclipart::eval
