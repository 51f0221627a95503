// warp_scene: per-frame copies of a scene with warped points.
#include "aniclipart/deform/warp_scene.h"

#include <ATen/ATen.h>

#include "aniclipart/core/error.h"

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

void move_gradient(svg::Paint& paint, const svg::Affine& motion) {
  if (paint.kind == svg::Paint::Kind::Gradient) paint.gradient.to_canvas = motion * paint.gradient.to_canvas;
}

}  // namespace

int64_t scene_point_count(const svg::Scene& scene) {
  int64_t n = 0;
  for (const auto& p : scene.paths) n += static_cast<int64_t>(p.point_count());
  return n;
}

std::vector<svg::Scene> warp_scene(const svg::Scene& scene, const at::Tensor& points) {
  const int64_t np = scene_point_count(scene);
  ANICLIPART_CHECK(points.defined() && points.dim() == 3 && points.size(1) == np && points.size(2) == 2 &&
                       at::isFloatingType(points.scalar_type()),
                   "points must be a floating tensor of shape [Fr, ", np, ", 2], got ",
                   points.defined() ? points.sizes() : at::IntArrayRef{});
  const at::Tensor pts = points.detach().to(at::kCPU, at::kDouble).contiguous();
  const auto* p = pts.data_ptr<double>();
  std::vector<svg::Scene> out;
  out.reserve(points.size(0));
  for (int64_t f = 0; f < points.size(0); ++f) {
    svg::Scene s = scene;
    const double* q = p + f * np * 2;
    for (auto& path : s.paths) {
      const bool gradient =
          path.fill.kind == svg::Paint::Kind::Gradient || path.stroke.kind == svg::Paint::Kind::Gradient;
      if (gradient) {
        std::vector<svg::Vec2> rest;
        for (const auto& c : path.contours) rest.insert(rest.end(), c.points.begin(), c.points.end());
        const svg::Affine motion = fit_similarity(rest, q);
        move_gradient(path.fill, motion);
        move_gradient(path.stroke, motion);
      }
      for (auto& c : path.contours)
        for (auto& v : c.points) {
          v.x = q[0], v.y = q[1];
          q += 2;
        }
    }
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace aniclipart::deform
