#include "aniclipart/vector_anim/vector_animation.h"

#include <cmath>
#include <string>

#include "aniclipart/core/error.h"

namespace aniclipart::vector_anim {

namespace {

std::string path_name(const svg::Path& p, size_t i) {
  return p.id.empty() ? str_cat("path ", i) : str_cat("path ", i, " (id \"", p.id, "\")");
}

const char* kind_name(svg::Paint::Kind k) {
  switch (k) {
    case svg::Paint::Kind::None: return "none";
    case svg::Paint::Kind::Solid: return "solid";
    case svg::Paint::Kind::Gradient: return "gradient";
    case svg::Paint::Kind::Image: return "picture";
  }
  return "?";
}

void check_paint(const svg::Paint& p, const svg::Paint& p0, size_t f, const std::string& where, const char* what) {
  if (p.kind != p0.kind)
    throw usage_error(str_cat("frame ", f, ", ", where, ": ", what, " is ", kind_name(p.kind), ", frame 0 has ",
                              kind_name(p0.kind)));
  if (p.kind == svg::Paint::Kind::Image && p.image.picture != p0.image.picture)
    throw usage_error(str_cat("frame ", f, ", ", where, ": ", what, " shows another picture than frame 0"));
  if (p.kind == svg::Paint::Kind::Gradient) {
    if (p.gradient.type != p0.gradient.type)
      throw usage_error(str_cat("frame ", f, ", ", where, ": ", what, " gradient type differs from frame 0"));
    if (p.gradient.stops.size() != p0.gradient.stops.size())
      throw usage_error(str_cat("frame ", f, ", ", where, ": ", what, " gradient has ", p.gradient.stops.size(),
                                " stops, frame 0 has ", p0.gradient.stops.size()));
  }
}

bool finite(svg::Vec2 v) { return std::isfinite(v.x) && std::isfinite(v.y); }

}  // namespace

void validate_animation(const VectorAnimation& a) {
  if (a.frames.empty()) throw usage_error("vector animation: no frames");
  if (!std::isfinite(a.fps) || a.fps <= 0) throw usage_error(str_cat("vector animation: fps must be > 0, got ", a.fps));
  const svg::Scene& s0 = a.frames[0];
  if (!(s0.width > 0) || !(s0.height > 0) || !std::isfinite(s0.width) || !std::isfinite(s0.height))
    throw usage_error(str_cat("vector animation: canvas size ", s0.width, "x", s0.height, " is not positive"));
  for (size_t f = 0; f < a.frames.size(); ++f) {
    const svg::Scene& s = a.frames[f];
    if (s.width != s0.width || s.height != s0.height)
      throw usage_error(str_cat("frame ", f, ": canvas ", s.width, "x", s.height, ", frame 0 has ", s0.width, "x",
                                s0.height));
    if (s.paths.size() != s0.paths.size())
      throw usage_error(str_cat("frame ", f, ": ", s.paths.size(), " paths, frame 0 has ", s0.paths.size()));
    for (size_t i = 0; i < s.paths.size(); ++i) {
      const svg::Path& p = s.paths[i];
      const svg::Path& p0 = s0.paths[i];
      const std::string where = path_name(p0, i);
      if (p.contours.size() != p0.contours.size())
        throw usage_error(str_cat("frame ", f, ", ", where, ": ", p.contours.size(), " contours, frame 0 has ",
                                  p0.contours.size()));
      for (size_t c = 0; c < p.contours.size(); ++c) {
        const svg::Contour& k = p.contours[c];
        const svg::Contour& k0 = p0.contours[c];
        if (k.points.size() != k0.points.size())
          throw usage_error(str_cat("frame ", f, ", ", where, ", contour ", c, ": ", k.points.size(),
                                    " points, frame 0 has ", k0.points.size()));
        if (!k.points.empty() && k.points.size() % 3 != 1)
          throw usage_error(str_cat("frame ", f, ", ", where, ", contour ", c, ": ", k.points.size(),
                                    " points is not 1 + 3n"));
        if (k.closed != k0.closed)
          throw usage_error(str_cat("frame ", f, ", ", where, ", contour ", c, ": closed flag differs from frame 0"));
        for (size_t j = 0; j < k.points.size(); ++j)
          if (!finite(k.points[j]))
            throw usage_error(str_cat("frame ", f, ", ", where, ", contour ", c, ", point ", j, " is not finite"));
      }
      check_paint(p.fill, p0.fill, f, where, "fill");
      check_paint(p.stroke, p0.stroke, f, where, "stroke");
    }
  }
}

double duration_seconds(const VectorAnimation& a) { return static_cast<double>(a.frames.size()) / a.fps; }

}  // namespace aniclipart::vector_anim
