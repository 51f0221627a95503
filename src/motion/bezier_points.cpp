// Bézier sampling on plain arrays.
#include "aniclipart/motion/bezier_points.h"

#include <cmath>

#include "aniclipart/core/error.h"

namespace aniclipart::motion {

std::vector<double> sample_bezier_points(const std::vector<double>& control, int64_t curves, int64_t order,
                                         const std::vector<double>& t) {
  ANICLIPART_CHECK(order >= 1, "order must be >= 1, got ", order);
  ANICLIPART_CHECK(curves >= 0 && static_cast<int64_t>(control.size()) == curves * (order + 1) * 2,
                   "control must hold ", curves, " x ", order + 1, " x 2 values, got ", control.size());
  std::vector<double> binom(order + 1, 1.0);
  for (int64_t i = 1; i <= order; ++i) binom[i] = binom[i - 1] * static_cast<double>(order - i + 1) / static_cast<double>(i);
  std::vector<double> out(t.size() * curves * 2, 0.0), basis(order + 1);
  for (size_t f = 0; f < t.size(); ++f) {
    for (int64_t i = 0; i <= order; ++i)  // pow(0, 0) = 1: the end points are exact
      basis[i] = binom[i] * std::pow(t[f], static_cast<double>(i)) * std::pow(1 - t[f], static_cast<double>(order - i));
    for (int64_t k = 0; k < curves; ++k) {
      double x = 0, y = 0;
      const double* c = control.data() + k * (order + 1) * 2;
      for (int64_t i = 0; i <= order; ++i) x += basis[i] * c[2 * i], y += basis[i] * c[2 * i + 1];
      out[(f * curves + k) * 2] = x, out[(f * curves + k) * 2 + 1] = y;
    }
  }
  return out;
}

}  // namespace aniclipart::motion
