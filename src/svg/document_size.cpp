#include "aniclipart/svg/document_size.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "aniclipart/core/error.h"
#include "svg/number_lexer.h"

namespace aniclipart::svg {

ViewBoxStatus parse_view_box(std::string_view text, ViewBox& out) {
  detail::Cursor c(text);
  double v[4];
  detail::skip_ws(c);
  for (int i = 0; i < 4; ++i) {
    if (i > 0) detail::skip_comma_ws(c);
    if (detail::read_number(c, v[i]) != detail::NumberStatus::Ok) return ViewBoxStatus::Invalid;
  }
  detail::skip_ws(c);
  if (!c.at_end()) return ViewBoxStatus::Invalid;
  for (double& x : v) x = detail::round_to_float(x);
  if (!(v[2] > 0) || !(v[3] > 0)) return ViewBoxStatus::Empty;
  out = ViewBox{v[0], v[1], v[2], v[3]};
  return ViewBoxStatus::Ok;
}

bool parse_preserve_aspect_ratio(std::string_view text, PreserveAspectRatio& out) {
  using A = PreserveAspectRatio::Align;
  static const struct {
    const char* name;
    A align;
  } kAligns[] = {{"none", A::None},         {"xMinYMin", A::XMinYMin}, {"xMidYMin", A::XMidYMin},
                 {"xMaxYMin", A::XMaxYMin}, {"xMinYMid", A::XMinYMid}, {"xMidYMid", A::XMidYMid},
                 {"xMaxYMid", A::XMaxYMid}, {"xMinYMax", A::XMinYMax}, {"xMidYMax", A::XMidYMax},
                 {"xMaxYMax", A::XMaxYMax}};
  detail::Cursor c(text);
  auto word = [&]() {
    detail::skip_ws(c);
    const char* b = c.p;
    while (!c.at_end() && !detail::is_ws(c.peek())) ++c.p;
    return std::string(b, c.p);
  };
  std::string w = word();
  if (w == "defer") w = word();
  PreserveAspectRatio r;
  bool found = false;
  for (const auto& a : kAligns)
    if (w == a.name) {
      r.align = a.align;
      found = true;
    }
  if (!found) return false;
  w = word();
  if (w == "slice") r.slice = true;
  else if (!w.empty() && w != "meet") return false;
  if (!word().empty()) return false;
  out = r;
  return true;
}

Affine view_box_transform(const ViewBox& vb, const PreserveAspectRatio& par, double x, double y, double w,
                          double h) {
  using A = PreserveAspectRatio::Align;
  double sx = w / vb.w, sy = h / vb.h;
  if (par.align == A::None) return Affine{sx, 0, 0, sy, x - vb.x * sx, y - vb.y * sy};
  const double s = par.slice ? std::max(sx, sy) : std::min(sx, sy);
  const double cw = vb.w * s, ch = vb.h * s;
  double fx = 0, fy = 0;  // 0 min, 0.5 mid, 1 max
  switch (par.align) {
    case A::XMidYMin: case A::XMidYMid: case A::XMidYMax: fx = 0.5; break;
    case A::XMaxYMin: case A::XMaxYMid: case A::XMaxYMax: fx = 1; break;
    default: break;
  }
  switch (par.align) {
    case A::XMinYMid: case A::XMidYMid: case A::XMaxYMid: fy = 0.5; break;
    case A::XMinYMax: case A::XMidYMax: case A::XMaxYMax: fy = 1; break;
    default: break;
  }
  const double tx = x + (w - cw) * fx - vb.x * s;
  const double ty = y + (h - ch) * fy - vb.y * s;
  return Affine{s, 0, 0, s, tx, ty};
}

std::optional<Vec2> intrinsic_size_px(const RootSizeAttributes& a) {
  auto absolute = [](const std::optional<Length>& l) { return l && l->unit != Length::Unit::Percent; };
  auto px = [&](const Length& l) {
    Length r = l;
    r.value = detail::round_to_float(r.value);
    return length_to_px(r, a.font_size, 0);
  };
  const bool aw = absolute(a.width), ah = absolute(a.height);
  if (aw && ah) return Vec2{px(*a.width), px(*a.height)};
  if (!a.view_box) return std::nullopt;
  const ViewBox& vb = *a.view_box;
  if (aw) {
    const double w = px(*a.width);
    return Vec2{w, w * vb.h / vb.w};
  }
  if (ah) {
    const double h = px(*a.height);
    return Vec2{h * vb.w / vb.h, h};
  }
  return Vec2{vb.w, vb.h};
}

Vec2 rsvg_output_size_exact(double w, double h, const OutputSizeRequest& r) {
  ANICLIPART_CHECK(w > 0 && h > 0 && std::isfinite(w) && std::isfinite(h),
                   "the natural size must be positive, got ", w, " x ", h);
  ANICLIPART_CHECK((!r.width || *r.width > 0) && (!r.height || *r.height > 0) && r.zoom_x > 0 && r.zoom_y > 0,
                   "width, height and zoom must be positive");
  auto fit = [](double iw, double ih, double bw, double bh) {
    const double s = std::min(bw / iw, bh / ih);  // xMinYMin meet
    return Vec2{iw * s, ih * s};
  };
  const bool no_zoom = r.zoom_x == 1 && r.zoom_y == 1;
  if (!r.width && !r.height) return Vec2{w * r.zoom_x, h * r.zoom_y};
  if (no_zoom && r.width && r.height)
    return r.keep_aspect_ratio ? fit(w, h, *r.width, *r.height) : Vec2{*r.width, *r.height};
  if (no_zoom && r.width) return Vec2{*r.width, h * *r.width / w};
  if (no_zoom && r.height) return Vec2{w * *r.height / h, *r.height};
  // A zoom and a maximum size.
  const Vec2 scaled{w * r.zoom_x, h * r.zoom_y};
  if (r.width && r.height) {
    if (scaled.x <= *r.width && scaled.y <= *r.height) return scaled;
    return r.keep_aspect_ratio ? fit(scaled.x, scaled.y, *r.width, *r.height) : Vec2{*r.width, *r.height};
  }
  if (r.width) {
    if (scaled.x <= *r.width) return scaled;
    return r.keep_aspect_ratio ? Vec2{*r.width, scaled.y * (*r.width / scaled.x)} : Vec2{*r.width, scaled.y};
  }
  if (scaled.y <= *r.height) return scaled;
  return r.keep_aspect_ratio ? Vec2{scaled.x * (*r.height / scaled.y), *r.height} : Vec2{scaled.x, *r.height};
}

PixelSize rsvg_output_size(double w, double h, const OutputSizeRequest& request) {
  const Vec2 s = rsvg_output_size_exact(w, h, request);
  ANICLIPART_CHECK(s.x < 2147483647.0 && s.y < 2147483647.0, "output size too large: ", s.x, " x ", s.y);
  return PixelSize{static_cast<int>(std::ceil(s.x)), static_cast<int>(std::ceil(s.y))};
}

}  // namespace aniclipart::svg
