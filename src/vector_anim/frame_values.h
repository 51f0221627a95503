// Internals shared by the vector writers: rounding, per-frame value lists, affine decomposition.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "aniclipart/svg/scene.h"

namespace aniclipart::vector_anim::detail {

/// `v` rounded to `decimals` decimals (< 0: unchanged); -0 becomes 0.
inline double round_to(double v, int decimals) {
  if (decimals < 0) return v;
  const double k = std::pow(10.0, decimals);
  const double r = std::round(v * k) / k;
  return r == 0 ? 0.0 : r;
}

/// A copy of `scene` with every contour point rounded (see round_to).
svg::Scene rounded_points(const svg::Scene& scene, int decimals);

/// Shortest round-trip decimal text of `v`.
std::string num(double v);

/// An affine map as translate(tx, ty) · rotate(angle_deg) · skewX(skew_deg) · scale(sx, sy),
/// the form SMIL's <animateTransform> types can express.
struct AffineParts {
  double tx = 0, ty = 0, angle_deg = 0, skew_deg = 0, sx = 1, sy = 1;
};

/// Decomposes `m` (det ≠ 0) as above: QR of the linear part with sx > 0; sy carries a reflection.
AffineParts decompose(const svg::Affine& m);

/// The map AffineParts describe.
svg::Affine compose(const AffineParts& p);

}  // namespace aniclipart::vector_anim::detail
