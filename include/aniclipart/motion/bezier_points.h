// Bézier curves sampled on plain arrays (float64, no LibTorch): the playback side of
// motion/bezier.h, with the same Bernstein form.
#pragma once

#include <cstdint>
#include <vector>

namespace aniclipart::motion {

/// Samples K curves of order n >= 1 at the times t (in [0, 1]):
///  control: K × (n+1) × 2 values, row-major (curve, control point, x/y), canvas pixels;
/// returns #t × K × 2 values, row-major: positions[f, k] = Σ_i C(n, i) t_f^i (1 − t_f)^(n − i) · control[k, i]
/// (the values of motion::sample_bezier, to rounding). Throws aniclipart::Error(Usage) if n < 1 or
/// control.size() != K (n+1) 2.
std::vector<double> sample_bezier_points(const std::vector<double>& control, int64_t curves, int64_t order,
                                         const std::vector<double>& t);

}  // namespace aniclipart::motion
