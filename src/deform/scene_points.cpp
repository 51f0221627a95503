// scene_points: a scene with warped points, on plain arrays.
#include "aniclipart/deform/scene_points.h"

#include <cmath>


namespace aniclipart::deform {
namespace {

// The least-squares similarity (rotation, uniform scale, translation; no reflection) taking the
// points `from` to `to` (Umeyama in 2-D). Identity when `from` has no spread.
svg::Affine fit_similarity(const std::vector<svg::Vec2>& from, const double* to) {
  const size_t n = from.size();
  if (n == 0) return {};
  double fx = 0, fy = 0, tx = 0, ty = 0;
  for (size_t i = 0; i < n; ++i) fx += from[i].x, fy += from[i].y, tx += to[2 * i], ty += to[2 * i + 1];
  fx /= n, fy /= n, tx /= n, ty /= n;
  double a = 0, b = 0, s2 = 0;
  for (size_t i = 0; i < n; ++i) {
    const double x = from[i].x - fx, y = from[i].y - fy, u = to[2 * i] - tx, v = to[2 * i + 1] - ty;
    a += x * u + y * v, b += x * v - y * u, s2 += x * x + y * y;
  }
  if (!(s2 > 1e-18)) return svg::Affine::translate(tx - fx, ty - fy);
  const double c = a / s2, s = b / s2;
  // x' = c x − s y + e, y' = s x + c y + f, with the centroid mapped to the centroid.
  return {c, s, -s, c, tx - (c * fx - s * fy), ty - (s * fx + c * fy)};
}

// The least-squares affine map taking `from` to `to` (the similarity when the points are collinear).
svg::Affine fit_affine(const std::vector<svg::Vec2>& from, const double* to) {
  const size_t n = from.size();
  if (n < 3) return fit_similarity(from, to);
  double fx = 0, fy = 0, tx = 0, ty = 0;
  for (size_t i = 0; i < n; ++i) fx += from[i].x, fy += from[i].y, tx += to[2 * i], ty += to[2 * i + 1];
  fx /= n, fy /= n, tx /= n, ty /= n;
  double sxx = 0, sxy = 0, syy = 0, ux = 0, uy = 0, vx = 0, vy = 0;
  for (size_t i = 0; i < n; ++i) {
    const double x = from[i].x - fx, y = from[i].y - fy, u = to[2 * i] - tx, v = to[2 * i + 1] - ty;
    sxx += x * x, sxy += x * y, syy += y * y, ux += u * x, uy += u * y, vx += v * x, vy += v * y;
  }
  const double det = sxx * syy - sxy * sxy;
  if (!(std::fabs(det) > 1e-12 * (sxx * syy + 1e-300))) return fit_similarity(from, to);
  // [a c; b d] = [ux uy; vx vy] · inverse([sxx sxy; sxy syy])
  const double i00 = syy / det, i01 = -sxy / det, i11 = sxx / det;
  const double a = ux * i00 + uy * i01, c = ux * i01 + uy * i11, b = vx * i00 + vy * i01, d = vx * i01 + vy * i11;
  return {a, b, c, d, tx - (a * fx + c * fy), ty - (b * fx + d * fy)};
}

void move_paint(svg::Paint& paint, const svg::Affine& similarity, const svg::Affine& affine) {
  if (paint.kind == svg::Paint::Kind::Gradient) paint.gradient.to_canvas = similarity * paint.gradient.to_canvas;
  if (paint.kind == svg::Paint::Kind::Image) paint.image.to_canvas = affine * paint.image.to_canvas;
}

}  // namespace

int64_t scene_point_count(const svg::Scene& scene) {
  int64_t n = 0;
  for (const auto& p : scene.paths) n += static_cast<int64_t>(p.point_count());
  return n;
}

svg::Scene warp_scene_frame(const svg::Scene& scene, const double* q) {
  svg::Scene s = scene;
  for (auto& path : s.paths) {
    auto sampled = [](const svg::Paint& p) {
      return p.kind == svg::Paint::Kind::Gradient || p.kind == svg::Paint::Kind::Image;
    };
    if (sampled(path.fill) || sampled(path.stroke)) {
      std::vector<svg::Vec2> rest;
      for (const auto& c : path.contours) rest.insert(rest.end(), c.points.begin(), c.points.end());
      const svg::Affine similarity = fit_similarity(rest, q), affine = fit_affine(rest, q);
      move_paint(path.fill, similarity, affine);
      move_paint(path.stroke, similarity, affine);
    }
    for (auto& c : path.contours)
      for (auto& v : c.points) {
        v.x = q[0], v.y = q[1];
        q += 2;
      }
  }
  return s;
}

}  // namespace aniclipart::deform
