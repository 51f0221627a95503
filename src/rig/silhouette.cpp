// Silhouette masks (CPU rasterizer) and their tracing into outline polygons (OpenCV).
#include "aniclipart/rig/silhouette.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "aniclipart/core/error.h"
#include "aniclipart/raster/render_rgba.h"

namespace aniclipart::rig {

namespace {

cv::Mat as_mat(Mask& m) { return cv::Mat(m.height, m.width, CV_8UC1, m.pixels.data()); }
cv::Mat as_mat(const Mask& m) {
  return cv::Mat(m.height, m.width, CV_8UC1, const_cast<uint8_t*>(m.pixels.data()));
}

svg::Paint opaque(const svg::Paint& p) {
  if (!p.visible()) return svg::Paint{};
  if (p.kind == svg::Paint::Kind::Image) {  // a picture's own alpha outlines it (a PNG sticker)
    svg::Paint q = p;
    q.opacity = 1;
    return q;
  }
  svg::Paint q;
  q.kind = svg::Paint::Kind::Solid;
  q.color = {0, 0, 0, 1};
  q.opacity = 1;
  return q;
}

std::vector<svg::Vec2> to_canvas_ring(const Mask& mask, const std::vector<cv::Point>& pts) {
  std::vector<svg::Vec2> ring;
  ring.reserve(pts.size());
  for (const auto& p : pts) {
    const svg::Vec2 q = mask.to_canvas(p.x + 0.5, p.y + 0.5);
    if (!ring.empty() && ring.back() == q) continue;
    ring.push_back(q);
  }
  while (ring.size() > 1 && ring.front() == ring.back()) ring.pop_back();
  return ring;
}

// Simplifies one contour with decreasing epsilon until the ring is simple (or the raw contour is reached).
std::vector<svg::Vec2> simplify_ring(const Mask& mask, const std::vector<cv::Point>& contour, double eps_px) {
  std::vector<svg::Vec2> best;
  for (double eps = eps_px;; eps *= 0.5) {
    std::vector<cv::Point> approx;
    if (eps >= 0.25)
      cv::approxPolyDP(contour, approx, eps, true);
    else
      approx = contour;
    std::vector<svg::Vec2> ring = to_canvas_ring(mask, approx);
    if (ring.size() >= 3 && ring_is_simple(ring)) return ring;
    if (best.empty()) best = ring;
    if (eps < 0.25) break;
  }
  return best;
}

}  // namespace

Mask render_silhouette(const svg::Scene& scene, const std::vector<int>& paths, const SilhouetteOptions& options) {
  ANICLIPART_CHECK(options.scale > 0 && std::isfinite(options.scale), "scale must be positive, got ", options.scale);
  ANICLIPART_CHECK(scene.width > 0 && scene.height > 0, "scene has no canvas size");
  svg::Scene s;
  s.width = scene.width;
  s.height = scene.height;
  std::vector<int> chosen = paths;
  if (chosen.empty())
    for (size_t i = 0; i < scene.paths.size(); ++i) chosen.push_back(static_cast<int>(i));
  // Clip paths and masks still apply (what they hide is not part of the shape): the groups are
  // kept with opacity 1, the chosen paths' masks come along with their own paints, and the other
  // chosen paths are painted opaque.
  using Role = svg::OpacityGroup::Role;
  const auto& groups = scene.opacity_groups;
  // Filters do not count: a drop shadow or a glow is not part of the shape.
  for (const auto& g : groups) s.opacity_groups.push_back({g.id, 1, g.parent, g.role, g.depth, -1});
  auto mask_of = [&](int path) {  // a mask group enclosing the path, or −1
    for (int g = scene.paths[path].opacity_group; g >= 0 && g < static_cast<int>(groups.size()); g = groups[g].parent)
      if (groups[g].role != Role::Content) return g;
    return -1;
  };
  std::vector<char> used(groups.size(), 0);  // groups enclosing a chosen painted path
  for (int i : chosen) {
    ANICLIPART_CHECK(i >= 0 && i < static_cast<int>(scene.paths.size()), "path index ", i, " out of range");
    if (mask_of(i) >= 0) continue;
    for (int g = scene.paths[i].opacity_group; g >= 0 && g < static_cast<int>(groups.size()); g = groups[g].parent)
      used[g] = 1;
  }
  std::vector<char> take(scene.paths.size(), 0);
  for (int i : chosen) take[i] = mask_of(i) < 0;
  // A mask's path is needed when one of the masks enclosing it (innermost first: a mask's own
  // mask hangs off a group inside the outer mask) masks a group that holds a chosen path.
  for (size_t i = 0; i < scene.paths.size(); ++i)
    for (int g = scene.paths[i].opacity_group; g >= 0 && g < static_cast<int>(groups.size()); g = groups[g].parent)
      if (groups[g].role != Role::Content && groups[g].parent >= 0 && used[groups[g].parent]) {
        take[i] = 2;
        break;
      }
  double x0 = 0, y0 = 0, x1 = scene.width, y1 = scene.height;
  for (size_t i = 0; i < scene.paths.size(); ++i) {
    if (!take[i]) continue;
    svg::Path p = scene.paths[i];
    if (take[i] == 1) {
      p.fill = opaque(p.fill);
      p.stroke = opaque(p.stroke);
      p.opacity = 1;
    }
    for (const auto& c : p.contours)
      for (const auto& q : c.points) {
        if (!std::isfinite(q.x) || !std::isfinite(q.y)) continue;
        x0 = std::min(x0, q.x), y0 = std::min(y0, q.y), x1 = std::max(x1, q.x), y1 = std::max(y1, q.y);
      }
    s.paths.push_back(std::move(p));
  }
  x0 -= options.margin, y0 -= options.margin, x1 += options.margin, y1 += options.margin;
  Mask mask;
  mask.scale = std::min(options.scale, 4096.0 / std::max(x1 - x0, y1 - y0));
  mask.offset_x = std::round(-x0 * mask.scale);
  mask.offset_y = std::round(-y0 * mask.scale);
  mask.width = static_cast<int>(std::ceil((x1 - x0) * mask.scale)) + 1;
  mask.height = static_cast<int>(std::ceil((y1 - y0) * mask.scale)) + 1;
  raster::RenderOptions ro;
  ro.width = mask.width;
  ro.height = mask.height;
  ro.view = svg::Affine::translate(mask.offset_x, mask.offset_y) * svg::Affine::scale(mask.scale, mask.scale);
  const raster::RgbaImage img = raster::render_scene_rgba(s, ro);
  mask.pixels.resize(static_cast<size_t>(mask.width) * mask.height);
  const float thr = static_cast<float>(options.threshold);
  for (size_t i = 0; i < mask.pixels.size(); ++i) mask.pixels[i] = img.pixels[4 * i + 3] > thr ? 255 : 0;
  // Keep a one-pixel empty frame so contours never run along the image border.
  for (int x = 0; x < mask.width; ++x) mask.pixels[x] = mask.pixels[static_cast<size_t>(mask.height - 1) * mask.width + x] = 0;
  for (int y = 0; y < mask.height; ++y) mask.pixels[static_cast<size_t>(y) * mask.width] = mask.pixels[static_cast<size_t>(y) * mask.width + mask.width - 1] = 0;
  return mask;
}

Mask alpha_silhouette(const imageio::ImageRgba8& image, double texture_scale, double texture_offset_x,
                      double texture_offset_y, double canvas_width, double canvas_height,
                      const SilhouetteOptions& options) {
  ANICLIPART_CHECK(options.scale > 0 && std::isfinite(options.scale), "scale must be positive, got ", options.scale);
  ANICLIPART_CHECK(canvas_width > 0 && canvas_height > 0, "canvas size must be positive");
  ANICLIPART_CHECK(texture_scale > 0 && std::isfinite(texture_scale), "texture scale must be positive");
  ANICLIPART_CHECK(image.width > 0 && image.height > 0 &&
                       image.pixels.size() == static_cast<size_t>(image.width) * image.height * 4,
                   "image must be width·height·4 bytes with a positive size");
  const double x0 = -options.margin, y0 = -options.margin;
  const double x1 = canvas_width + options.margin, y1 = canvas_height + options.margin;
  Mask mask;
  mask.scale = std::min(options.scale, 4096.0 / std::max(x1 - x0, y1 - y0));
  mask.offset_x = std::round(-x0 * mask.scale);
  mask.offset_y = std::round(-y0 * mask.scale);
  mask.width = static_cast<int>(std::ceil((x1 - x0) * mask.scale)) + 1;
  mask.height = static_cast<int>(std::ceil((y1 - y0) * mask.scale)) + 1;
  mask.pixels.assign(static_cast<size_t>(mask.width) * mask.height, 0);
  auto alpha = [&](int64_t x, int64_t y) -> double {
    if (x < 0 || y < 0 || x >= image.width || y >= image.height) return 0.0;
    return image.pixels[(static_cast<size_t>(y) * image.width + x) * 4 + 3] / 255.0;
  };
  // One-pixel empty frame (as render_silhouette keeps) so contours never run along the border.
  for (int row = 1; row + 1 < mask.height; ++row)
    for (int col = 1; col + 1 < mask.width; ++col) {
      const svg::Vec2 c = mask.to_canvas(col + 0.5, row + 0.5);
      const double sx = c.x * texture_scale + texture_offset_x - 0.5, sy = c.y * texture_scale + texture_offset_y - 0.5;
      if (!(sx > -1 && sy > -1 && sx < image.width && sy < image.height)) continue;
      const double fx0 = std::floor(sx), fy0 = std::floor(sy), fx = sx - fx0, fy = sy - fy0;
      const auto ix = static_cast<int64_t>(fx0), iy = static_cast<int64_t>(fy0);
      const double a = (1 - fy) * ((1 - fx) * alpha(ix, iy) + fx * alpha(ix + 1, iy)) +
                       fy * ((1 - fx) * alpha(ix, iy + 1) + fx * alpha(ix + 1, iy + 1));
      if (a > options.threshold) mask.pixels[static_cast<size_t>(row) * mask.width + col] = 255;
    }
  return mask;
}

std::vector<OutlinePolygon> trace_outlines(const Mask& mask, double epsilon, double min_region_area,
                                           double min_hole_area) {
  std::vector<std::vector<cv::Point>> contours;
  std::vector<cv::Vec4i> hier;
  cv::Mat m = as_mat(mask).clone();
  cv::findContours(m, contours, hier, cv::RETR_CCOMP, cv::CHAIN_APPROX_NONE);
  const double eps_px = epsilon * mask.scale;
  const double area_px = min_region_area * mask.scale * mask.scale;
  const double hole_px = min_hole_area * mask.scale * mask.scale;
  std::vector<OutlinePolygon> out;
  for (size_t i = 0; i < contours.size(); ++i) {
    if (hier[i][3] >= 0) continue;  // a hole: handled with its parent
    // The traced ring runs through pixel centres, half a pixel inside the region: add that back.
    if (std::abs(cv::contourArea(contours[i])) + 0.5 * cv::arcLength(contours[i], true) < area_px) continue;
    OutlinePolygon poly;
    poly.outer = simplify_ring(mask, contours[i], eps_px);
    if (poly.outer.size() < 3 || std::abs(signed_area(poly.outer)) * mask.scale * mask.scale < 0.25) continue;
    if (signed_area(poly.outer) < 0) std::reverse(poly.outer.begin(), poly.outer.end());
    for (int h = hier[i][2]; h >= 0; h = hier[h][0]) {
      if (std::abs(cv::contourArea(contours[h])) < hole_px) continue;
      std::vector<svg::Vec2> hole = simplify_ring(mask, contours[h], eps_px);
      if (hole.size() < 3 || std::abs(signed_area(hole)) * mask.scale * mask.scale < 0.5) continue;
      if (signed_area(hole) > 0) std::reverse(hole.begin(), hole.end());
      poly.holes.push_back(std::move(hole));
    }
    out.push_back(std::move(poly));
  }
  return out;
}

Mask open_mask(const Mask& mask, int radius) {
  Mask r = mask;
  if (radius <= 0) return r;
  cv::Mat src = as_mat(mask), dst = as_mat(r);
  cv::morphologyEx(src, dst, cv::MORPH_OPEN,
                   cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2 * radius + 1, 2 * radius + 1)));
  return r;
}

Mask close_mask(const Mask& mask, int radius) {
  Mask r = mask;
  if (radius <= 0) return r;
  cv::Mat src = as_mat(mask), dst = as_mat(r);
  cv::morphologyEx(src, dst, cv::MORPH_CLOSE,
                   cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * radius + 1, 2 * radius + 1)),
                   cv::Point(-1, -1), 1, cv::BORDER_CONSTANT, cv::Scalar(0));
  cv::bitwise_or(src, dst, dst);
  return r;
}

Mask dilate_mask(const Mask& mask, int radius) {
  Mask r = mask;
  if (radius <= 0) return r;
  cv::Mat src = as_mat(mask), dst = as_mat(r);
  cv::dilate(src, dst, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * radius + 1, 2 * radius + 1)));
  // Keep the empty frame.
  for (int x = 0; x < r.width; ++x) r.pixels[x] = r.pixels[static_cast<size_t>(r.height - 1) * r.width + x] = 0;
  for (int y = 0; y < r.height; ++y) r.pixels[static_cast<size_t>(y) * r.width] = r.pixels[static_cast<size_t>(y) * r.width + r.width - 1] = 0;
  return r;
}

void cover_points(Mask& mask, const std::vector<svg::Contour>& contours, const std::vector<svg::Vec2>& points,
                  double radius) {
  cv::Mat m = as_mat(mask);
  constexpr int kShift = 4;  // sub-pixel precision of the drawing calls
  const double f = 1 << kShift;
  auto px = [&](svg::Vec2 p) {
    const svg::Vec2 q = mask.to_mask(p);
    // Mask pixel (c, r) has its centre at c + ½; OpenCV draws at integer centres.
    return cv::Point(static_cast<int>(std::lround((q.x - 0.5) * f)), static_cast<int>(std::lround((q.y - 0.5) * f)));
  };
  for (const auto& c : contours) {
    if (c.points.size() == 1) cv::circle(m, px(c.points[0]), 0, cv::Scalar(255), cv::FILLED, cv::LINE_8, kShift);
    for (size_t s = 0; s + 3 < c.points.size(); s += 3) {
      std::vector<cv::Point> quad{px(c.points[s]), px(c.points[s + 1]), px(c.points[s + 2]), px(c.points[s + 3])};
      std::vector<cv::Point> hull;
      cv::convexHull(quad, hull);
      cv::fillConvexPoly(m, hull, cv::Scalar(255), cv::LINE_8, kShift);
      cv::polylines(m, hull, true, cv::Scalar(255), 1, cv::LINE_8, kShift);
    }
    if (c.closed && c.points.size() > 1 && c.points.back() != c.points.front())
      cv::line(m, px(c.points.back()), px(c.points.front()), cv::Scalar(255), 1, cv::LINE_8, kShift);
  }
  const int r = std::max(0, static_cast<int>(std::lround(radius * f)));
  for (const auto& p : points) cv::circle(m, px(p), r, cv::Scalar(255), cv::FILLED, cv::LINE_8, kShift);
}

double distance_to_foreground(const Mask& mask, svg::Vec2 p) {
  const svg::Vec2 q = mask.to_mask(p);
  const int c = static_cast<int>(std::floor(q.x)), r = static_cast<int>(std::floor(q.y));
  if (c >= 0 && r >= 0 && c < mask.width && r < mask.height && mask.pixels[static_cast<size_t>(r) * mask.width + c])
    return 0;
  double best = std::numeric_limits<double>::infinity();
  for (int y = 0; y < mask.height; ++y)
    for (int x = 0; x < mask.width; ++x)
      if (mask.pixels[static_cast<size_t>(y) * mask.width + x])
        best = std::min(best, std::hypot(x + 0.5 - q.x, y + 0.5 - q.y));
  return best / mask.scale;
}

}  // namespace aniclipart::rig
