#include "aniclipart/svg/shapes.h"

#include <algorithm>

#include "aniclipart/svg/arc_to_cubics.h"
#include "svg/number_lexer.h"

namespace aniclipart::svg {

namespace {
void append(Contour& c, const Cubic& q) {
  c.points.push_back(q[1]);
  c.points.push_back(q[2]);
  c.points.push_back(q[3]);
}
void append_line(Contour& c, Vec2 to) { append(c, line_cubic(c.points.back(), to)); }
void append_arc(Contour& c, double rx, double ry, Vec2 to) {
  std::vector<Cubic> qs;
  arc_to_cubics(c.points.back(), rx, ry, 0, false, true, to, qs);
  for (const Cubic& q : qs) append(c, q);
}
}  // namespace

std::vector<Contour> rect_contours(double x, double y, double w, double h, double rx, double ry) {
  if (!(w > 0) || !(h > 0)) return {};
  rx = std::clamp(rx, 0.0, w / 2);
  ry = std::clamp(ry, 0.0, h / 2);
  Contour c;
  c.closed = true;
  if (rx == 0 || ry == 0) {
    c.points.push_back({x, y});
    append_line(c, {x + w, y});
    append_line(c, {x + w, y + h});
    append_line(c, {x, y + h});
    return {c};
  }
  c.points.push_back({x + rx, y});
  append_line(c, {x + w - rx, y});
  append_arc(c, rx, ry, {x + w, y + ry});
  append_line(c, {x + w, y + h - ry});
  append_arc(c, rx, ry, {x + w - rx, y + h});
  append_line(c, {x + rx, y + h});
  append_arc(c, rx, ry, {x, y + h - ry});
  append_line(c, {x, y + ry});
  append_arc(c, rx, ry, {x + rx, y});
  // Drop the zero-length straight pieces that rx = w/2 or ry = h/2 produce.
  Contour out;
  out.closed = true;
  out.points.push_back(c.points[0]);
  for (size_t i = 0; i + 3 < c.points.size(); i += 3) {
    const Vec2 a = c.points[i], b = c.points[i + 3];
    if (a == b && c.points[i + 1] == a && c.points[i + 2] == a) continue;
    out.points.insert(out.points.end(), c.points.begin() + static_cast<long>(i) + 1,
                      c.points.begin() + static_cast<long>(i) + 4);
  }
  return {out};
}

std::vector<Contour> ellipse_contours(double cx, double cy, double rx, double ry) {
  if (!(rx > 0) || !(ry > 0)) return {};
  Contour c;
  c.closed = true;
  c.points.push_back({cx + rx, cy});
  append_arc(c, rx, ry, {cx, cy + ry});
  append_arc(c, rx, ry, {cx - rx, cy});
  append_arc(c, rx, ry, {cx, cy - ry});
  append_arc(c, rx, ry, {cx + rx, cy});
  return {c};
}

std::vector<Contour> line_contours(double x1, double y1, double x2, double y2) {
  Contour c;
  c.points.push_back({x1, y1});
  append_line(c, {x2, y2});
  return {c};
}

std::vector<Contour> poly_contours(std::string_view points, bool closed, bool& error, bool& out_of_range) {
  error = false;
  out_of_range = false;
  detail::Cursor cur(points);
  std::vector<Vec2> pts;
  detail::skip_ws(cur);
  while (!cur.at_end()) {
    double x, y;
    auto st = detail::read_number(cur, x);
    if (st == detail::NumberStatus::Ok) {
      detail::skip_comma_ws(cur);
      st = detail::read_number(cur, y);
    }
    if (st != detail::NumberStatus::Ok) {
      error = true;
      out_of_range = st == detail::NumberStatus::OutOfRange;
      break;
    }
    pts.push_back({x, y});
    detail::skip_comma_ws(cur);
  }
  if (pts.size() < 2) return {};
  Contour c;
  c.closed = closed;
  c.points.push_back(pts[0]);
  for (size_t i = 1; i < pts.size(); ++i) append_line(c, pts[i]);
  return {c};
}

}  // namespace aniclipart::svg
