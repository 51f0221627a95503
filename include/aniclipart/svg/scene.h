// svg::Scene — the one data structure everything downstream consumes: cubic Bézier paths with their
// paints, in paint order, in canvas pixels (x right, y down, origin at the canvas' top-left corner).
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace aniclipart::svg {

/// A point or vector in canvas pixels.
struct Vec2 {
  double x = 0, y = 0;
};
inline Vec2 operator+(Vec2 a, Vec2 b) { return {a.x + b.x, a.y + b.y}; }
inline Vec2 operator-(Vec2 a, Vec2 b) { return {a.x - b.x, a.y - b.y}; }
inline Vec2 operator*(double s, Vec2 a) { return {s * a.x, s * a.y}; }
inline bool operator==(Vec2 a, Vec2 b) { return a.x == b.x && a.y == b.y; }
inline bool operator!=(Vec2 a, Vec2 b) { return !(a == b); }
inline double dot(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }
inline double cross(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }
inline double length(Vec2 a) { return std::hypot(a.x, a.y); }

/// 2-D affine map in SVG's matrix(a b c d e f) order: x' = a x + c y + e, y' = b x + d y + f.
struct Affine {
  double a = 1, b = 0, c = 0, d = 1, e = 0, f = 0;

  Vec2 apply(Vec2 p) const { return {a * p.x + c * p.y + e, b * p.x + d * p.y + f}; }
  /// Applies only the linear part (for vectors).
  Vec2 apply_linear(Vec2 v) const { return {a * v.x + c * v.y, b * v.x + d * v.y}; }
  double det() const { return a * d - b * c; }
  /// this ∘ rhs: first rhs, then this.
  Affine operator*(const Affine& r) const {
    return {a * r.a + c * r.b, b * r.a + d * r.b, a * r.c + c * r.d,
            b * r.c + d * r.d, a * r.e + c * r.f + e, b * r.e + d * r.f + f};
  }
  /// Inverse; the caller checks det() != 0 first.
  Affine inverse() const {
    const double k = 1.0 / det();
    return {d * k, -b * k, -c * k, a * k, (c * f - d * e) * k, (b * e - a * f) * k};
  }
  static Affine translate(double tx, double ty) { return {1, 0, 0, 1, tx, ty}; }
  static Affine scale(double sx, double sy) { return {sx, 0, 0, sy, 0, 0}; }
  bool operator==(const Affine& o) const {
    return a == o.a && b == o.b && c == o.c && d == o.d && e == o.e && f == o.f;
  }
};

/// sRGB colour with straight (not premultiplied) alpha, every channel in [0, 1].
struct Rgba {
  float r = 0, g = 0, b = 0, a = 1;
  bool operator==(const Rgba& o) const { return r == o.r && g == o.g && b == o.b && a == o.a; }
};

enum class Spread { Pad, Reflect, Repeat };

/// One gradient stop; `color.a` already includes stop-opacity.
struct GradientStop {
  double offset = 0;  ///< in [0, 1], non-decreasing along the stop list
  Rgba color;
  bool operator==(const GradientStop& o) const { return offset == o.offset && color == o.color; }
};

/// A linear or radial gradient, resolved: href inheritance applied, objectBoundingBox units and
/// gradientTransform folded into `to_canvas`.
struct Gradient {
  enum class Type { Linear, Radial };
  Type type = Type::Linear;
  std::string id;            ///< source element id, for diagnostics and the SVG writer
  Vec2 p0, p1;               ///< linear: start and end point (x1,y1)-(x2,y2), gradient space
  Vec2 center, focal;        ///< radial: (cx,cy) and (fx,fy), gradient space
  double radius = 0;         ///< radial: r, gradient space
  double focal_radius = 0;   ///< radial: fr (SVG 2), gradient space
  Affine to_canvas;          ///< gradient space → canvas pixels
  Spread spread = Spread::Pad;
  std::vector<GradientStop> stops;  ///< at least one stop
};

/// A raster picture (what an SVG <image> shows): 8-bit straight RGBA, row-major, top row first.
struct Picture {
  int width = 0, height = 0;
  std::vector<uint8_t> rgba;  ///< width·height·4 bytes
};

/// A picture as a paint: picture pixel space (x in [0, width], y in [0, height], texel (i, j) centred
/// at (i + ½, j + ½)) mapped to the canvas by `to_canvas`. Sampled bilinearly in premultiplied
/// alpha (nearest texel when `smooth` is false: image-rendering optimizeSpeed / pixelated), the
/// edge texels extended beyond the picture. An <image> is a rectangle path filled with one.
struct ImagePaint {
  std::string id;                          ///< source element id, for diagnostics and the writers
  std::shared_ptr<const Picture> picture;  ///< shared by the frames of an animation (never null)
  Affine to_canvas;                        ///< picture pixels → canvas pixels
  bool smooth = true;
};

/// How a fill or stroke is painted.
struct Paint {
  enum class Kind { None, Solid, Gradient, Image };
  Kind kind = Kind::None;
  Rgba color;          ///< Kind::Solid
  Gradient gradient;   ///< Kind::Gradient
  ImagePaint image;    ///< Kind::Image
  float opacity = 1;   ///< fill-opacity or stroke-opacity, in [0, 1]
  bool visible() const { return kind != Kind::None && opacity > 0; }
};

enum class FillRule { NonZero, EvenOdd };
enum class LineCap { Butt, Round, Square };
enum class LineJoin { Miter, Round, Bevel };

/// Stroke geometry, in canvas pixels (the element's transform scale folded in).
struct StrokeStyle {
  double width = 1;
  LineCap cap = LineCap::Butt;
  LineJoin join = LineJoin::Miter;
  double miter_limit = 4;
  std::vector<double> dashes;  ///< stroke-dasharray in canvas pixels (empty: solid)
  double dash_offset = 0;
};

/// One subpath: a chain of cubic Bézier segments.
/// `points` = [P0, C0a, C0b, P1, C1a, C1b, P2, …]: 1 + 3·n points for n segments, canvas pixels.
/// A closed contour ends where it starts only if the source drew the closing segment; `closed`
/// says whether the subpath was closed (Z), which implies a straight closing segment when the last
/// point differs from the first.
struct Contour {
  std::vector<Vec2> points;
  bool closed = false;
  size_t segment_count() const { return points.empty() ? 0 : (points.size() - 1) / 3; }
};

/// One filter primitive (feGaussianBlur, feOffset, feFlood, feMerge, feComposite, feColorMatrix,
/// feBlend), resolved to canvas pixels.
struct FilterPrimitive {
  enum class Type { GaussianBlur, Offset, Flood, Merge, Composite, ColorMatrix, Blend };
  /// feComposite operators.
  enum class Operator { Over, In, Out, Atop, Xor, Arithmetic };
  /// feBlend modes (SVG 1.1's five and the other CSS Compositing modes).
  enum class BlendMode {
    Normal, Multiply, Screen, Darken, Lighten, Overlay, ColorDodge, ColorBurn, HardLight, SoftLight,
    Difference, Exclusion, Hue, Saturation, Color, Luminosity
  };
  static constexpr int kSourceGraphic = -1, kSourceAlpha = -2;
  Type type = Type::GaussianBlur;
  /// Inputs: kSourceGraphic, kSourceAlpha or the index of an earlier primitive (Merge: any
  /// number, bottom first; Blur, Offset, ColorMatrix: one; Composite and Blend: in, in2; Flood:
  /// none).
  std::vector<int> inputs;
  /// The primitive subregion, canvas pixels relative to the filter region's top-left corner;
  /// absent: the whole filter region.
  bool has_subregion = false;
  double sub_x0 = 0, sub_y0 = 0, sub_x1 = 0, sub_y1 = 0;
  double std_dev_x = 0, std_dev_y = 0;  ///< GaussianBlur, canvas pixels (0: no blur that way)
  Vec2 offset;                          ///< Offset (dx, dy), canvas pixels
  Rgba flood{0, 0, 0, 1};               ///< Flood colour, alpha including flood-opacity
  Operator composite = Operator::Over;  ///< Composite: in `op` in2
  double k1 = 0, k2 = 0, k3 = 0, k4 = 0;  ///< Composite Arithmetic: k1·i1·i2 + k2·i1 + k3·i2 + k4
  /// ColorMatrix: 4 × 5 row-major on the un-premultiplied (R, G, B, A, 1); every type (matrix,
  /// saturate, hueRotate, luminanceToAlpha) resolved to its matrix.
  std::vector<double> matrix;
  BlendMode blend = BlendMode::Normal;  ///< Blend: in over in2 with this mode
  bool linear_rgb = true;               ///< color-interpolation-filters: linearRGB (the default) or sRGB
};

/// A filter effect on an OpacityGroup: its content is rendered on its own, the primitives run on
/// that image in order (the last one's result is drawn), then clipping, masking and opacity apply.
/// The filter region follows the content: it is the canvas bounding box of the group's path
/// points grown by `grow_*` (canvas pixels, negative to shrink), so it moves with the mesh.
struct Filter {
  std::string id;
  double grow_left = 0, grow_top = 0, grow_right = 0, grow_bottom = 0;
  std::vector<FilterPrimitive> primitives;  ///< at least one
};

/// A group composited on its own: its paths are composited together, then faded as one (opacity
/// below 1) and/or masked. A group of role MaskAlpha or MaskLuminance is not painted: it is the
/// mask of its parent group. Its paths are composited like any others, the result is reduced to one
/// value per pixel (alpha, or the luminance 0.2125 R + 0.7154 G + 0.0721 B of the premultiplied
/// colour), and the parent group is multiplied by it when it closes. A group has at most one
/// mask child, and its mask's paths come after all its other paths. Clip paths are alpha masks
/// whose paths are opaque black fills (the clip-rule as fill rule); a nested viewport's clip is
/// one such rectangle. Mask paths are ordinary paths: they move with everything else.
struct OpacityGroup {
  enum class Role { Content, MaskAlpha, MaskLuminance };
  std::string id;
  float opacity = 1;
  int parent = -1;  ///< enclosing group, or -1
  Role role = Role::Content;
  /// How many entries of its paths' Path::groups lie outside this group (-1: not recorded; the SVG
  /// writer then matches the group to a Path::groups entry by id). Content groups made for an SVG
  /// container are its entry (Path::groups[depth] is their id); mask groups and their hosts are
  /// no container's entry and sit between entries depth − 1 and depth.
  int depth = -1;
  int filter = -1;  ///< index into Scene::filters, or -1 (a filtered group has no mask child)
};

/// One painted element: an SVG shape (path, rect, circle, …) resolved to cubic contours.
struct Path {
  std::string id;                   ///< source element id ("" when it has none)
  std::string element;              ///< source element name: "path", "rect", "circle", …
  std::vector<std::string> groups;  ///< ids of the enclosing <g>/<use>/<symbol>, outermost first ("" for id-less)
  std::vector<Contour> contours;
  Paint fill;
  FillRule fill_rule = FillRule::NonZero;
  Paint stroke;
  StrokeStyle stroke_style;
  float opacity = 1;          ///< the element's own `opacity` (fill and stroke faded together)
  int opacity_group = -1;     ///< innermost enclosing OpacityGroup, or -1
  size_t point_count() const {
    size_t n = 0;
    for (const auto& c : contours) n += c.points.size();
    return n;
  }
};

/// A whole clipart: paths in paint order (paths[0] is painted first).
struct Scene {
  double width = 0, height = 0;       ///< canvas size in pixels (not rounded)
  std::vector<Path> paths;
  std::vector<OpacityGroup> opacity_groups;
  std::vector<Filter> filters;
  std::vector<std::string> warnings;  ///< one line per unsupported feature kind met, naming it
};

}  // namespace aniclipart::svg
