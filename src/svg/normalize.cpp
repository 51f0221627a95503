#include "aniclipart/svg/normalize.h"

#include <algorithm>
#include <cmath>

#include "aniclipart/core/error.h"
#include "aniclipart/svg/geometry.h"

namespace aniclipart::svg {

namespace {

constexpr size_t kMaxPoints = 50000000;

void transform_paint(Paint& p, const Affine& t) {
  if (p.kind == Paint::Kind::Gradient) p.gradient.to_canvas = t * p.gradient.to_canvas;
  if (p.kind == Paint::Kind::Image) p.image.to_canvas = t * p.image.to_canvas;
}

}  // namespace

Scene normalize(const Scene& scene, const NormalizeOptions& o) {
  ANICLIPART_CHECK(o.canvas_size > 0 && std::isfinite(o.canvas_size), "canvas must be positive, got ",
                   o.canvas_size);
  ANICLIPART_CHECK(o.min_point_distance >= 0, "min_point_distance must be >= 0, got ", o.min_point_distance);
  ANICLIPART_CHECK(scene.width > 0 && scene.height > 0, "the scene has no size (", scene.width, " x ",
                   scene.height, ")");
  const double n_px = o.canvas_size;
  const double s = n_px / std::max(scene.width, scene.height);
  const Affine t{s, 0, 0, s, n_px / 2 - s * scene.width / 2, n_px / 2 - s * scene.height / 2};

  Scene out;
  out.width = out.height = n_px;
  out.opacity_groups = scene.opacity_groups;
  out.warnings = scene.warnings;
  size_t total_points = 0;
  const double min_d = o.min_point_distance;
  for (const Path& src : scene.paths) {
    Path p = src;
    p.contours.clear();
    transform_paint(p.fill, t);
    transform_paint(p.stroke, t);
    p.stroke_style.width *= s;
    for (double& d : p.stroke_style.dashes) d *= s;
    p.stroke_style.dash_offset *= s;
    for (const Contour& c0 : src.contours) {
      if (c0.points.empty()) continue;
      std::vector<Vec2> pts(c0.points.size());
      for (size_t i = 0; i < pts.size(); ++i) pts[i] = t.apply(c0.points[i]);
      if (c0.closed && pts.size() > 1 && pts.back() != pts.front()) {
        const Cubic q = line_cubic(pts.back(), pts.front());
        pts.insert(pts.end(), {q[1], q[2], q[3]});
      }
      // Duplicate / zero-length removal with snapping.
      std::vector<Vec2> kept{pts[0]};
      Vec2 last = pts[0];
      for (size_t i = 0; i + 3 < pts.size(); i += 3) {
        const Vec2 end = pts[i + 3];
        if (length(end - last) <= min_d) continue;
        kept.insert(kept.end(), {pts[i + 1], pts[i + 2], end});
        last = end;
      }
      Contour c;
      c.closed = c0.closed;
      if (kept.size() == 1) {
        if (!c.closed) continue;
        c.points = std::move(kept);
        p.contours.push_back(std::move(c));
        continue;
      }
      c.points.push_back(kept[0]);
      for (size_t i = 0; i + 3 < kept.size(); i += 3) {
        const Cubic q{kept[i], kept[i + 1], kept[i + 2], kept[i + 3]};
        size_t n = 1;
        if (o.max_segment_length > 0) {
          const double len = cubic_length(q);
          const double pieces = std::ceil(len / o.max_segment_length);
          if (!(pieces <= 1e6))
            throw Error(ErrorKind::BadInput, str_cat("normalize: a segment of length ", len,
                                                     " px would need more than 10^6 pieces"));
          n = std::max<size_t>(1, static_cast<size_t>(pieces));
        }
        for (size_t k = 0; k < n; ++k) {
          const double t0 = static_cast<double>(k) / static_cast<double>(n);
          const double t1 = static_cast<double>(k + 1) / static_cast<double>(n);
          const Cubic piece = n == 1 ? q : cubic_piece(q, t0, t1);
          c.points.insert(c.points.end(), {piece[1], piece[2], piece[3]});
        }
      }
      total_points += c.points.size();
      if (total_points > kMaxPoints)
        throw Error(ErrorKind::BadInput, str_cat("normalize: the scene would have more than ", kMaxPoints,
                                                 " points after splitting"));
      p.contours.push_back(std::move(c));
    }
    if (p.contours.empty()) continue;
    out.paths.push_back(std::move(p));
  }
  return out;
}

}  // namespace aniclipart::svg
