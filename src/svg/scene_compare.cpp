#include "aniclipart/svg/scene_compare.h"

#include <sstream>

namespace aniclipart::svg {

namespace {

// Records the first difference; every check returns false once one is found.
class Diff {
 public:
  explicit Diff(std::string* out) : out_(out) {}
  template <typename T>
  bool eq(const std::string& where, const T& a, const T& b) {
    if (a == b) return true;
    if (out_) {
      std::ostringstream os;
      os.precision(17);
      os << where << ": " << a << " vs " << b;
      *out_ = os.str();
    }
    return false;
  }
  bool fail(const std::string& what) {
    if (out_) *out_ = what;
    return false;
  }

 private:
  std::string* out_;
};

std::string at(const std::string& base, size_t i) { return base + "[" + std::to_string(i) + "]"; }

bool affine_eq(Diff& d, const std::string& w, const Affine& a, const Affine& b) {
  return d.eq(w + ".a", a.a, b.a) && d.eq(w + ".b", a.b, b.b) && d.eq(w + ".c", a.c, b.c) && d.eq(w + ".d", a.d, b.d) &&
         d.eq(w + ".e", a.e, b.e) && d.eq(w + ".f", a.f, b.f);
}
bool vec_eq(Diff& d, const std::string& w, Vec2 a, Vec2 b) { return d.eq(w + ".x", a.x, b.x) && d.eq(w + ".y", a.y, b.y); }
bool rgba_eq(Diff& d, const std::string& w, const Rgba& a, const Rgba& b) {
  return d.eq(w + ".r", a.r, b.r) && d.eq(w + ".g", a.g, b.g) && d.eq(w + ".b", a.b, b.b) && d.eq(w + ".a", a.a, b.a);
}

bool gradient_eq(Diff& d, const std::string& w, const Gradient& a, const Gradient& b) {
  if (!d.eq(w + ".type", static_cast<int>(a.type), static_cast<int>(b.type)) || !d.eq(w + ".id", a.id, b.id) ||
      !vec_eq(d, w + ".p0", a.p0, b.p0) || !vec_eq(d, w + ".p1", a.p1, b.p1) ||
      !vec_eq(d, w + ".center", a.center, b.center) || !vec_eq(d, w + ".focal", a.focal, b.focal) ||
      !d.eq(w + ".radius", a.radius, b.radius) || !d.eq(w + ".focal_radius", a.focal_radius, b.focal_radius) ||
      !affine_eq(d, w + ".to_canvas", a.to_canvas, b.to_canvas) ||
      !d.eq(w + ".spread", static_cast<int>(a.spread), static_cast<int>(b.spread)) ||
      !d.eq(w + ".stops.size", a.stops.size(), b.stops.size()))
    return false;
  for (size_t i = 0; i < a.stops.size(); ++i)
    if (!d.eq(at(w + ".stops", i) + ".offset", a.stops[i].offset, b.stops[i].offset) ||
        !rgba_eq(d, at(w + ".stops", i) + ".color", a.stops[i].color, b.stops[i].color))
      return false;
  return true;
}

bool paint_eq(Diff& d, const std::string& w, const Paint& a, const Paint& b) {
  return d.eq(w + ".kind", static_cast<int>(a.kind), static_cast<int>(b.kind)) &&
         rgba_eq(d, w + ".color", a.color, b.color) && gradient_eq(d, w + ".gradient", a.gradient, b.gradient) &&
         d.eq(w + ".opacity", a.opacity, b.opacity);
}

bool path_eq(Diff& d, const std::string& w, const Path& a, const Path& b) {
  if (!d.eq(w + ".id", a.id, b.id) || !d.eq(w + ".element", a.element, b.element) ||
      !d.eq(w + ".groups.size", a.groups.size(), b.groups.size()))
    return false;
  for (size_t i = 0; i < a.groups.size(); ++i)
    if (!d.eq(at(w + ".groups", i), a.groups[i], b.groups[i])) return false;
  if (!d.eq(w + ".contours.size", a.contours.size(), b.contours.size())) return false;
  for (size_t i = 0; i < a.contours.size(); ++i) {
    const Contour &ca = a.contours[i], &cb = b.contours[i];
    const std::string cw = at(w + ".contours", i);
    if (!d.eq(cw + ".closed", ca.closed, cb.closed) || !d.eq(cw + ".points.size", ca.points.size(), cb.points.size()))
      return false;
    for (size_t k = 0; k < ca.points.size(); ++k)
      if (!vec_eq(d, at(cw + ".points", k), ca.points[k], cb.points[k])) return false;
  }
  const StrokeStyle &sa = a.stroke_style, &sb = b.stroke_style;
  if (!paint_eq(d, w + ".fill", a.fill, b.fill) ||
      !d.eq(w + ".fill_rule", static_cast<int>(a.fill_rule), static_cast<int>(b.fill_rule)) ||
      !paint_eq(d, w + ".stroke", a.stroke, b.stroke) || !d.eq(w + ".stroke_style.width", sa.width, sb.width) ||
      !d.eq(w + ".stroke_style.cap", static_cast<int>(sa.cap), static_cast<int>(sb.cap)) ||
      !d.eq(w + ".stroke_style.join", static_cast<int>(sa.join), static_cast<int>(sb.join)) ||
      !d.eq(w + ".stroke_style.miter_limit", sa.miter_limit, sb.miter_limit) ||
      !d.eq(w + ".stroke_style.dashes.size", sa.dashes.size(), sb.dashes.size()) ||
      !d.eq(w + ".stroke_style.dash_offset", sa.dash_offset, sb.dash_offset) ||
      !d.eq(w + ".opacity", a.opacity, b.opacity) || !d.eq(w + ".opacity_group", a.opacity_group, b.opacity_group))
    return false;
  for (size_t i = 0; i < sa.dashes.size(); ++i)
    if (!d.eq(at(w + ".stroke_style.dashes", i), sa.dashes[i], sb.dashes[i])) return false;
  return true;
}

}  // namespace

bool scenes_equal(const Scene& a, const Scene& b, std::string* difference) {
  Diff d(difference);
  if (!d.eq("width", a.width, b.width) || !d.eq("height", a.height, b.height) ||
      !d.eq("paths.size", a.paths.size(), b.paths.size()) ||
      !d.eq("opacity_groups.size", a.opacity_groups.size(), b.opacity_groups.size()) ||
      !d.eq("warnings.size", a.warnings.size(), b.warnings.size()))
    return false;
  for (size_t i = 0; i < a.paths.size(); ++i)
    if (!path_eq(d, at("paths", i), a.paths[i], b.paths[i])) return false;
  for (size_t i = 0; i < a.opacity_groups.size(); ++i) {
    const std::string w = at("opacity_groups", i);
    if (!d.eq(w + ".id", a.opacity_groups[i].id, b.opacity_groups[i].id) ||
        !d.eq(w + ".opacity", a.opacity_groups[i].opacity, b.opacity_groups[i].opacity) ||
        !d.eq(w + ".parent", a.opacity_groups[i].parent, b.opacity_groups[i].parent) ||
        !d.eq(w + ".role", static_cast<int>(a.opacity_groups[i].role), static_cast<int>(b.opacity_groups[i].role)) ||
        // depth −1 means "not recorded" (hand-made scenes): it matches any depth.
        (a.opacity_groups[i].depth >= 0 && b.opacity_groups[i].depth >= 0 &&
         !d.eq(w + ".depth", a.opacity_groups[i].depth, b.opacity_groups[i].depth)))
      return false;
  }
  for (size_t i = 0; i < a.warnings.size(); ++i)
    if (!d.eq(at("warnings", i), a.warnings[i], b.warnings[i])) return false;
  return true;
}

}  // namespace aniclipart::svg
