#include "stroke_outline.h"

#include <algorithm>
#include <cmath>

namespace aniclipart::raster {
namespace {

using svg::Vec2;
constexpr double kPi = 3.14159265358979323846;

template <typename S> using P2 = Point2<S>;
template <typename S> P2<S> add(const P2<S>& a, const P2<S>& b) { return {a.x + b.x, a.y + b.y}; }
template <typename S> P2<S> sub(const P2<S>& a, const P2<S>& b) { return {a.x - b.x, a.y - b.y}; }
template <typename S> P2<S> mul(const S& k, const P2<S>& a) { return {k * a.x, k * a.y}; }
template <typename S> S dot2(const P2<S>& a, const P2<S>& b) { return a.x * b.x + a.y * b.y; }
template <typename S> S cross2(const P2<S>& a, const P2<S>& b) { return a.x * b.y - a.y * b.x; }
template <typename S> P2<S> left_normal(const P2<S>& d) { return {-d.y, d.x}; }
template <typename S> P2<S> unit(const P2<S>& v) {
  using std::sqrt;
  const S l = sqrt(dot2(v, v));
  return value_of(l) > 0 ? mul(S(1.0) / l, v) : P2<S>{S(0.0), S(0.0)};
}

int arc_steps(double radius, double angle, double tolerance) {
  if (radius <= tolerance) return std::max(1, static_cast<int>(std::ceil(std::fabs(angle) / (kPi / 2))));
  const double step = 2 * std::acos(std::max(-1.0, 1 - tolerance / radius));
  return std::max(1, std::min(1024, static_cast<int>(std::ceil(std::fabs(angle) / step))));
}

template <typename S>
struct Builder {
  const std::vector<Vec2>& pts;
  const svg::StrokeStyle& style;
  double tolerance;
  double h;
  const std::function<void(OutlinePolygon<S>&&)>& sink;

  // Centreline point k as a variable in local slot `slot` (0, 1 or 2).
  P2<S> var(int k, int slot) const;

  void emit(std::vector<P2<S>>&& v, int r0, int r1 = -1, int r2 = -1) const {
    if (v.size() < 3) return;
    double area = 0;
    for (size_t i = 0, n = v.size(); i < n; ++i) {
      const P2<S>& a = v[i];
      const P2<S>& b = v[(i + 1) % n];
      area += value_of(a.x) * value_of(b.y) - value_of(b.x) * value_of(a.y);
    }
    if (area < 0) std::reverse(v.begin(), v.end());
    OutlinePolygon<S> poly;
    poly.vertices = std::move(v);
    poly.refs[0] = r0, poly.refs[1] = r1, poly.refs[2] = r2;
    sink(std::move(poly));
  }

  void append_arc(std::vector<P2<S>>& out, const P2<S>& c, const S& a0, const S& sweep) const {
    using std::cos;
    using std::sin;
    const int n = arc_steps(h, value_of(sweep), tolerance);
    for (int k = 0; k <= n; ++k) {
      const S a = a0 + sweep * S(static_cast<double>(k) / n);
      out.push_back({c.x + S(h) * cos(a), c.y + S(h) * sin(a)});
    }
  }

  void disc(int k) const {
    std::vector<P2<S>> v;
    append_arc(v, var(k, 0), S(0.0), S(2 * kPi));
    v.pop_back();
    emit(std::move(v), k);
  }

  void quad(int i, int j) const {
    const P2<S> a = var(i, 0), b = var(j, 1);
    const P2<S> nn = mul(S(h), left_normal(unit(sub(b, a))));
    emit({add(a, nn), add(b, nn), sub(b, nn), sub(a, nn)}, i, j);
  }

  // Join at centreline point k between the segments (prev → k) and (k → next).
  void join(int prev, int k, int next) const {
    using std::atan2;
    using std::sqrt;
    const P2<S> q0 = var(prev, 0), p = var(k, 1), q2 = var(next, 2);
    const P2<S> d1 = unit(sub(p, q0)), d2 = unit(sub(q2, p));
    const double cr = value_of(cross2(d1, d2)), dt = value_of(dot2(d1, d2));
    if (std::fabs(cr) < 1e-12 && dt > 0) return;  // straight on
    const S side(cr > 0 ? -1.0 : 1.0);             // the outer side is opposite to the turn
    const P2<S> n1 = mul(side, left_normal(d1)), n2 = mul(side, left_normal(d2));
    const P2<S> o1 = add(p, mul(S(h), n1)), o2 = add(p, mul(S(h), n2));
    if (style.join == svg::LineJoin::Round) {
      if (std::fabs(cr) < 1e-12) {  // full reversal
        disc(k);
        return;
      }
      const S a0 = atan2(n1.y, n1.x);
      S sweep = atan2(n2.y, n2.x) - a0;
      while (value_of(sweep) > kPi) sweep = sweep - S(2 * kPi);
      while (value_of(sweep) < -kPi) sweep = sweep + S(2 * kPi);
      std::vector<P2<S>> w{p};
      append_arc(w, p, a0, sweep);
      emit(std::move(w), prev, k, next);
      return;
    }
    if (style.join == svg::LineJoin::Miter) {
      const P2<S> sum = add(n1, n2);
      const S len2 = dot2(sum, sum);
      // miter length / stroke width = 1 / cos(turn/2) = 2 / |n1 + n2|
      if (value_of(len2) > 1e-24 && 2.0 / std::sqrt(value_of(len2)) <= style.miter_limit) {
        emit({p, o1, add(p, mul(S(2 * h) / len2, sum)), o2}, prev, k, next);
        return;
      }
    }
    emit({p, o1, o2}, prev, k, next);  // bevel, and miters over the limit
  }

  // Cap at centreline point `end`, whose neighbour along the line is `inner`.
  void cap(int end, int inner) const {
    using std::atan2;
    if (style.cap == svg::LineCap::Butt) return;
    const P2<S> e = var(end, 0), q = var(inner, 1);
    const P2<S> d = unit(sub(e, q));  // outward
    const P2<S> n = left_normal(d);
    const P2<S> hn = mul(S(h), n), hd = mul(S(h), d);
    if (style.cap == svg::LineCap::Square) {
      emit({add(e, hn), add(add(e, hn), hd), add(sub(e, hn), hd), sub(e, hn)}, end, inner);
    } else {
      std::vector<P2<S>> v;
      const double sweep = value_of(cross2(n, d)) > 0 ? kPi : -kPi;  // from +n through d to −n
      append_arc(v, e, atan2(n.y, n.x), S(sweep));
      emit(std::move(v), end, inner);
    }
  }

  void run(bool closed) const {
    const int n = static_cast<int>(pts.size());
    if (n == 0 || !(h > 0)) return;
    if (n == 1) {  // zero-length subpath: round → dot, square → axis-aligned square
      if (style.cap == svg::LineCap::Round) disc(0);
      if (style.cap == svg::LineCap::Square) {
        const P2<S> c = var(0, 0);
        emit({{c.x - S(h), c.y - S(h)}, {c.x + S(h), c.y - S(h)}, {c.x + S(h), c.y + S(h)}, {c.x - S(h), c.y + S(h)}},
             0);
      }
      return;
    }
    const bool loop = closed && n > 2;
    const int segs = loop ? n : n - 1;
    for (int i = 0; i < segs; ++i) quad(i, (i + 1) % n);
    for (int i = 1; i < segs; ++i) join(i - 1, i, (i + 1) % n);
    if (loop) {
      join(n - 1, 0, 1);
    } else {
      cap(0, 1);
      cap(n - 1, n - 2);
    }
  }
};

template <>
P2<double> Builder<double>::var(int k, int) const {
  return {pts[k].x, pts[k].y};
}
template <>
P2<Dual<6>> Builder<Dual<6>>::var(int k, int slot) const {
  return {Dual<6>::variable(pts[k].x, 2 * slot), Dual<6>::variable(pts[k].y, 2 * slot + 1)};
}

}  // namespace

template <typename S>
void stroke_outline(const std::vector<Vec2>& pts, bool closed, const svg::StrokeStyle& style, double tolerance,
                    const std::function<void(OutlinePolygon<S>&&)>& emit) {
  Builder<S>{pts, style, tolerance, 0.5 * style.width, emit}.run(closed);
}

template void stroke_outline<double>(const std::vector<Vec2>&, bool, const svg::StrokeStyle&, double,
                                     const std::function<void(OutlinePolygon<double>&&)>&);
template void stroke_outline<Dual<6>>(const std::vector<Vec2>&, bool, const svg::StrokeStyle&, double,
                                      const std::function<void(OutlinePolygon<Dual<6>>&&)>&);

void stroke_polyline(const Polyline& line, const svg::StrokeStyle& style, double tolerance,
                     std::vector<Polygon>& out) {
  stroke_outline<double>(line.points, line.closed, style, tolerance, [&](OutlinePolygon<double>&& p) {
    Polygon poly;
    poly.reserve(p.vertices.size());
    for (const auto& v : p.vertices) poly.push_back({v.x, v.y});
    out.push_back(std::move(poly));
  });
}

std::vector<std::vector<DashPoint>> dash_points(const Polyline& line, const svg::StrokeStyle& style,
                                                std::vector<bool>* closed_out) {
  const int n = static_cast<int>(line.points.size());
  auto whole = [&] {
    std::vector<DashPoint> all;
    for (int i = 0; i < n; ++i) all.push_back({line.points[i], i, 0.0});
    if (closed_out) *closed_out = {line.closed};
    return std::vector<std::vector<DashPoint>>{all};
  };
  std::vector<double> pattern = style.dashes;
  double total = 0;
  for (double d : pattern) {
    if (d < 0 || !std::isfinite(d)) return whole();
    total += d;
  }
  if (pattern.empty() || !(total > 0) || n == 0) return whole();
  if (pattern.size() % 2 == 1) pattern.insert(pattern.end(), style.dashes.begin(), style.dashes.end());
  total *= pattern.size() == style.dashes.size() ? 1 : 2;

  double offset = std::fmod(style.dash_offset, total);
  if (offset < 0) offset += total;
  size_t idx = 0;
  while (offset >= pattern[idx]) {
    offset -= pattern[idx];
    idx = (idx + 1) % pattern.size();
  }
  double remaining = pattern[idx] - offset;  // length left in the current dash or gap
  bool on = idx % 2 == 0;

  std::vector<std::vector<DashPoint>> dashes;
  std::vector<DashPoint> cur;
  if (on) cur.push_back({line.points[0], 0, 0.0});
  const int segs = line.closed && n > 1 ? n : n - 1;
  for (int i = 0; i < segs; ++i) {
    const Vec2 a = line.points[i], b = line.points[(i + 1) % n];
    const double len = svg::length(b - a);
    double pos = 0;  // distance along this segment already consumed
    while (len - pos > remaining) {
      pos += remaining;
      const double t = pos / len;
      const DashPoint p{a + t * (b - a), i, t};
      cur.push_back(p);
      if (on) {
        dashes.push_back(std::move(cur));
        cur.clear();
      }
      on = !on;
      idx = (idx + 1) % pattern.size();
      remaining = pattern[idx];
    }
    remaining -= len - pos;
    if (on) cur.push_back({b, (i + 1) % n, 0.0});
  }
  if (on && cur.size() > 1) dashes.push_back(std::move(cur));
  for (auto& d : dashes)
    d.erase(std::unique(d.begin(), d.end(), [](const DashPoint& p, const DashPoint& q) { return p.p == q.p; }),
            d.end());
  if (closed_out) closed_out->assign(dashes.size(), false);
  return dashes;
}

std::vector<Polyline> dash_polyline(const Polyline& line, const svg::StrokeStyle& style) {
  std::vector<bool> closed;
  std::vector<Polyline> out;
  const auto pieces = dash_points(line, style, &closed);
  for (size_t k = 0; k < pieces.size(); ++k) {
    Polyline l;
    l.closed = closed[k];
    for (const auto& p : pieces[k]) l.points.push_back(p.p);
    out.push_back(std::move(l));
  }
  return out;
}

}  // namespace aniclipart::raster
