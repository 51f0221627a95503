#include "aniclipart/raster/filters.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include "aniclipart/raster/render_rgba.h"
#include "aniclipart/svg/scene_groups.h"
#include "parallel.h"

namespace aniclipart::raster {
namespace {

float srgb_to_linear(float c) { return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f); }
float linear_to_srgb(float c) { return c <= 0.0031308f ? c * 12.92f : 1.055f * std::pow(c, 1 / 2.4f) - 0.055f; }

// Converts a premultiplied image between sRGB and linearRGB (on the un-premultiplied colour).
void convert_space(RgbaImage& img, bool to_linear) {
  const int64_t n = static_cast<int64_t>(img.pixels.size() / 4);
  float* p = img.pixels.data();
  parallel_for(0, n, 4096, [&](int64_t b, int64_t e) {
    for (int64_t i = b; i < e; ++i) {
      float* q = p + 4 * i;
      const float a = q[3];
      if (!(a > 0)) continue;
      for (int c = 0; c < 3; ++c) {
        const float v = std::clamp(q[c] / a, 0.0f, 1.0f);
        q[c] = (to_linear ? srgb_to_linear(v) : linear_to_srgb(v)) * a;
      }
    }
  });
}

// The passes of one axis of the blur: boxes (size, lo) in order — output i of a box averages
// inputs [i − lo, i − lo + size − 1] — or one normalised kernel (odd length, centred).
struct BlurPlan {
  std::vector<std::pair<int, int>> boxes;
  std::vector<double> kernel;
  bool empty() const { return boxes.empty() && kernel.empty(); }
};

BlurPlan blur_plan(double sigma, bool adjoint) {
  BlurPlan plan;
  if (!(sigma > 0)) return plan;
  if (sigma >= 2.0) {
    const int d = static_cast<int>(std::floor(sigma * 3 * std::sqrt(2 * M_PI) / 4 + 0.5));
    if (d % 2 == 1) plan.boxes = {{d, (d - 1) / 2}, {d, (d - 1) / 2}, {d, (d - 1) / 2}};
    // Even d: two boxes of d, centred on the left and the right pixel boundary, then d + 1.
    else plan.boxes = {{d, d / 2}, {d, d / 2 - 1}, {d + 1, d / 2}};
    if (adjoint) {  // the transposed operator: the passes reversed, each window mirrored
      std::reverse(plan.boxes.begin(), plan.boxes.end());
      for (auto& [size, lo] : plan.boxes) lo = size - 1 - lo;
    }
  } else {
    const int r = static_cast<int>(std::ceil(3 * sigma));
    double total = 0;
    for (int k = -r; k <= r; ++k) total += plan.kernel.emplace_back(std::exp(-(k * k) / (2 * sigma * sigma)));
    for (double& v : plan.kernel) v /= total;  // symmetric: its own transpose
  }
  return plan;
}

// One box pass over a contiguous line of `n` samples of `ch` channels; outside is transparent.
template <typename T>
void box_pass(const T* in, T* out, int n, int ch, int size, int lo) {
  double sum[4] = {0, 0, 0, 0};
  // The first window, [−lo, size − 1 − lo], within the line only: O(min(n, size)) for any size.
  for (int k = std::max(0, -lo), last = std::min(n - 1, size - 1 - lo); k <= last; ++k)
    for (int c = 0; c < ch; ++c) sum[c] += in[k * ch + c];
  for (int i = 0; i < n; ++i) {
    for (int c = 0; c < ch; ++c) out[i * ch + c] = static_cast<T>(sum[c] / size);
    const int leave = i - lo, enter = i - lo + size;
    if (leave >= 0 && leave < n)
      for (int c = 0; c < ch; ++c) sum[c] -= in[leave * ch + c];
    if (enter >= 0 && enter < n)
      for (int c = 0; c < ch; ++c) sum[c] += in[enter * ch + c];
  }
}

template <typename T>
void kernel_pass(const T* in, T* out, int n, int ch, const std::vector<double>& w) {
  const int r = static_cast<int>(w.size() / 2);
  for (int i = 0; i < n; ++i) {
    double acc[4] = {0, 0, 0, 0};
    for (int k = -r; k <= r; ++k) {
      const int j = i + k;
      if (j < 0 || j >= n) continue;
      for (int c = 0; c < ch; ++c) acc[c] += w[static_cast<size_t>(k + r)] * in[j * ch + c];
    }
    for (int c = 0; c < ch; ++c) out[i * ch + c] = static_cast<T>(acc[c]);
  }
}

// Runs `plan` on `lines` lines of n samples of `ch` channels: sample i of line l at
// base + l·line_step + i·stride (channels contiguous).
template <typename T>
void blur_lines(T* base, int64_t lines, int n, int ch, int64_t stride, int64_t line_step, const BlurPlan& plan) {
  if (plan.empty() || n <= 0) return;
  parallel_for(0, lines, 8, [&](int64_t b, int64_t e) {
    std::vector<T> a(static_cast<size_t>(n) * ch), t(static_cast<size_t>(n) * ch);
    for (int64_t l = b; l < e; ++l) {
      T* line = base + l * line_step;
      for (int i = 0; i < n; ++i)
        for (int c = 0; c < ch; ++c) a[static_cast<size_t>(i) * ch + c] = line[i * stride + c];
      if (!plan.boxes.empty()) {
        for (const auto& [size, lo] : plan.boxes) {
          box_pass(a.data(), t.data(), n, ch, size, lo);
          std::swap(a, t);
        }
      } else {
        kernel_pass(a.data(), t.data(), n, ch, plan.kernel);
        std::swap(a, t);
      }
      for (int i = 0; i < n; ++i)
        for (int c = 0; c < ch; ++c) line[i * stride + c] = a[static_cast<size_t>(i) * ch + c];
    }
  });
}

// The blend function B(Cb, Cs) of feBlend on un-premultiplied RGB (W3C Compositing and Blending).
float lum(const float* c) { return 0.3f * c[0] + 0.59f * c[1] + 0.11f * c[2]; }
void clip_color(float* c) {
  const float l = lum(c), n = std::min({c[0], c[1], c[2]}), x = std::max({c[0], c[1], c[2]});
  for (int i = 0; i < 3; ++i) {
    if (n < 0 && l - n > 0) c[i] = l + (c[i] - l) * l / (l - n);
    if (x > 1 && x - l > 0) c[i] = l + (c[i] - l) * (1 - l) / (x - l);
  }
}
void set_lum(float* c, float l) {
  const float d = l - lum(c);
  for (int i = 0; i < 3; ++i) c[i] += d;
  clip_color(c);
}
float sat(const float* c) { return std::max({c[0], c[1], c[2]}) - std::min({c[0], c[1], c[2]}); }
void set_sat(float* c, float s) {
  const float n = std::min({c[0], c[1], c[2]}), x = std::max({c[0], c[1], c[2]});
  for (int i = 0; i < 3; ++i) c[i] = x > n ? (c[i] - n) * s / (x - n) : 0;
}

void blend_function(svg::FilterPrimitive::BlendMode m, const float* cb, const float* cs, float* out) {
  using B = svg::FilterPrimitive::BlendMode;
  auto hard_light = [](float b, float s) { return s <= 0.5f ? b * 2 * s : b + (2 * s - 1) - b * (2 * s - 1); };
  for (int i = 0; i < 3; ++i) out[i] = cs[i];
  switch (m) {
    case B::Hue:
      set_sat(out, sat(cb));
      set_lum(out, lum(cb));
      return;
    case B::Saturation:
      for (int i = 0; i < 3; ++i) out[i] = cb[i];
      set_sat(out, sat(cs));
      set_lum(out, lum(cb));
      return;
    case B::Color: set_lum(out, lum(cb)); return;
    case B::Luminosity:
      for (int i = 0; i < 3; ++i) out[i] = cb[i];
      set_lum(out, lum(cs));
      return;
    default: break;
  }
  for (int i = 0; i < 3; ++i) {
    const float b = cb[i], s = cs[i];
    float r = s;
    switch (m) {
      case B::Multiply: r = b * s; break;
      case B::Screen: r = b + s - b * s; break;
      case B::Darken: r = std::min(b, s); break;
      case B::Lighten: r = std::max(b, s); break;
      case B::Overlay: r = hard_light(s, b); break;
      case B::ColorDodge: r = b == 0 ? 0 : (s >= 1 ? 1 : std::min(1.0f, b / (1 - s))); break;
      case B::ColorBurn: r = b >= 1 ? 1 : (s <= 0 ? 0 : 1 - std::min(1.0f, (1 - b) / s)); break;
      case B::HardLight: r = hard_light(b, s); break;
      case B::SoftLight: {
        const float d = b <= 0.25f ? ((16 * b - 12) * b + 4) * b : std::sqrt(b);
        r = s <= 0.5f ? b - (1 - 2 * s) * b * (1 - b) : b + (2 * s - 1) * (d - b);
        break;
      }
      case B::Difference: r = std::abs(b - s); break;
      case B::Exclusion: r = b + s - 2 * b * s; break;
      default: break;
    }
    out[i] = r;
  }
}

// One pixel of feComposite: premultiplied i1 `op` i2, into out.
void composite_pixel(const svg::FilterPrimitive& p, const float* i1, const float* i2, float* out) {
  using Op = svg::FilterPrimitive::Operator;
  const float a1 = i1[3], a2 = i2[3];
  for (int c = 0; c < 4; ++c) {
    switch (p.composite) {
      case Op::Over: out[c] = i1[c] + i2[c] * (1 - a1); break;
      case Op::In: out[c] = i1[c] * a2; break;
      case Op::Out: out[c] = i1[c] * (1 - a2); break;
      case Op::Atop: out[c] = i1[c] * a2 + i2[c] * (1 - a1); break;
      case Op::Xor: out[c] = i1[c] * (1 - a2) + i2[c] * (1 - a1); break;
      case Op::Arithmetic:
        out[c] = std::clamp(static_cast<float>(p.k1 * i1[c] * i2[c] + p.k2 * i1[c] + p.k3 * i2[c] + p.k4), 0.0f, 1.0f);
        break;
    }
  }
  if (p.composite == Op::Arithmetic)
    for (int c = 0; c < 3; ++c) out[c] = std::min(out[c], out[3]);
}

// One pixel of feBlend: s (in, on top) over b (in2, the backdrop) with the blend function.
void blend_pixel(const svg::FilterPrimitive& p, const float* s, const float* b, float* out) {
  const float as = s[3], ab = b[3];
  out[3] = as + ab - as * ab;
  float cs[3], cb[3], r[3];
  for (int c = 0; c < 3; ++c) cs[c] = as > 0 ? s[c] / as : 0, cb[c] = ab > 0 ? b[c] / ab : 0;
  blend_function(p.blend, cb, cs, r);
  for (int c = 0; c < 3; ++c) out[c] = s[c] * (1 - ab) + b[c] * (1 - as) + as * ab * r[c];
}

// One pixel of feColorMatrix: the 4 × 5 matrix on the un-premultiplied colour, clamped.
void color_matrix_pixel(const std::vector<double>& m, const float* in, float* out) {
  const float a = in[3];
  const double c[4] = {a > 0 ? in[0] / a : 0.0, a > 0 ? in[1] / a : 0.0, a > 0 ? in[2] / a : 0.0, a};
  double r[4];
  for (int i = 0; i < 4; ++i)
    r[i] = std::clamp(m[5 * i] * c[0] + m[5 * i + 1] * c[1] + m[5 * i + 2] * c[2] + m[5 * i + 3] * c[3] + m[5 * i + 4],
                      0.0, 1.0);
  for (int i = 0; i < 3; ++i) out[i] = static_cast<float>(r[i] * r[3]);
  out[3] = static_cast<float>(r[3]);
}

struct Result {
  RgbaImage image;
  bool linear = false;
};

int nesting(const svg::Scene& s, int group) {
  int n = 0;
  for (int g = group; g >= 0 && n < 100000; g = s.opacity_groups[static_cast<size_t>(g)].parent) ++n;
  return n;
}

// Replaces filtered group g by a picture path (see resolve_filters).
void flatten_group(svg::Scene& s, int g, const RenderOptions& o) {
  svg::OpacityGroup& og = s.opacity_groups[static_cast<size_t>(g)];
  const svg::Filter filter = s.filters[static_cast<size_t>(og.filter)];
  double rx0, ry0, rx1, ry1;
  filter_region(s, g, rx0, ry0, rx1, ry1);
  og.filter = -1;
  std::vector<size_t> members;
  for (size_t i = 0; i < s.paths.size(); ++i)
    if (svg::group_within(s, s.paths[i].opacity_group, g)) members.push_back(i);
  if (members.empty() || filter.primitives.empty()) return;
  // The region's pixels (output), kept within reach of the visible canvas.
  double bx0 = 1e300, by0 = 1e300, bx1 = -1e300, by1 = -1e300;
  for (const svg::Vec2 c : {svg::Vec2{rx0, ry0}, svg::Vec2{rx1, ry0}, svg::Vec2{rx0, ry1}, svg::Vec2{rx1, ry1}}) {
    const svg::Vec2 q = o.view.apply(c);
    bx0 = std::min(bx0, q.x), by0 = std::min(by0, q.y), bx1 = std::max(bx1, q.x), by1 = std::max(by1, q.y);
  }
  const double scale = std::max(std::hypot(o.view.a, o.view.b), std::hypot(o.view.c, o.view.d));
  double reach = 2;
  for (const svg::FilterPrimitive& p : filter.primitives)
    reach += scale * (3 * std::max(p.std_dev_x, p.std_dev_y) + std::abs(p.offset.x) + std::abs(p.offset.y));
  // Content farther than the canvas' own size from it is left out of the region (its blur barely
  // reaches in), which bounds the region at 9× the output whatever the filter asks.
  reach = std::min(reach, std::max({64.0, static_cast<double>(o.width), static_cast<double>(o.height)}));
  const double ix0 = std::max(std::floor(bx0), -reach), iy0 = std::max(std::floor(by0), -reach);
  const double ix1 = std::min(std::ceil(bx1), o.width + reach), iy1 = std::min(std::ceil(by1), o.height + reach);
  std::vector<svg::Path> kept;
  kept.reserve(s.paths.size() - members.size() + 1);
  svg::Scene sub;
  sub.width = s.width, sub.height = s.height;
  // The group's subtree, re-rooted at g.
  std::vector<int> remap(s.opacity_groups.size(), -1);
  for (size_t k = 0; k < s.opacity_groups.size(); ++k)
    if (svg::group_within(s, static_cast<int>(k), g)) {
      remap[k] = static_cast<int>(sub.opacity_groups.size());
      sub.opacity_groups.push_back(s.opacity_groups[k]);
    }
  for (svg::OpacityGroup& q : sub.opacity_groups) q.parent = q.parent >= 0 ? remap[static_cast<size_t>(q.parent)] : -1;
  sub.opacity_groups[static_cast<size_t>(remap[static_cast<size_t>(g)])].parent = -1;
  sub.opacity_groups[static_cast<size_t>(remap[static_cast<size_t>(g)])].opacity = 1;
  for (svg::OpacityGroup& q : sub.opacity_groups) q.filter = -1;
  for (size_t i : members) {
    svg::Path p = s.paths[i];
    p.opacity_group = remap[static_cast<size_t>(p.opacity_group)];
    sub.paths.push_back(std::move(p));
  }
  svg::Path rep;
  rep.id = filter.id;
  rep.element = "filter";
  rep.groups = s.paths[members[0]].groups;
  rep.opacity = og.opacity;
  rep.opacity_group = og.parent;
  const bool drawn = ix1 > ix0 && iy1 > iy0 && (ix1 - ix0) * (iy1 - iy0) <= 1.0e8 &&
                     std::fabs(o.view.det()) > 1e-300;
  if (drawn) {
    RenderOptions ro = o;
    ro.width = static_cast<int>(ix1 - ix0);
    ro.height = static_cast<int>(iy1 - iy0);
    ro.view = svg::Affine::translate(-ix0, -iy0) * o.view;
    ro.background = svg::Rgba{0, 0, 0, 0};
    const RgbaImage source = render_scene_rgba(sub, ro);
    const RgbaImage out = run_filter(filter, source, static_cast<int>(ix0), static_cast<int>(iy0), o.view, {rx0, ry0});
    auto pic = std::make_shared<svg::Picture>();
    pic->width = out.width;
    pic->height = out.height;
    pic->rgba = to_straight_rgba8(out);
    const svg::Affine back = o.view.inverse();
    svg::Contour c;
    const svg::Vec2 corners[4] = {{ix0, iy0}, {ix1, iy0}, {ix1, iy1}, {ix0, iy1}};
    c.points.push_back(back.apply(corners[0]));
    for (int k = 1; k <= 4; ++k) {
      const svg::Vec2 a = back.apply(corners[k - 1]), b = back.apply(corners[k % 4]);
      c.points.push_back(a + (1.0 / 3) * (b - a));
      c.points.push_back(a + (2.0 / 3) * (b - a));
      c.points.push_back(b);
    }
    c.closed = true;
    rep.contours.push_back(std::move(c));
    rep.fill.kind = svg::Paint::Kind::Image;
    rep.fill.image.id = filter.id;
    rep.fill.image.picture = std::move(pic);
    rep.fill.image.to_canvas = back * svg::Affine::translate(ix0, iy0);
  }
  size_t m = 0;
  for (size_t i = 0; i < s.paths.size(); ++i) {
    if (m < members.size() && members[m] == i) {
      if (m == 0 && drawn) kept.push_back(rep);
      ++m;
      continue;
    }
    kept.push_back(std::move(s.paths[i]));
  }
  s.paths = std::move(kept);
}

}  // namespace

void gaussian_blur(RgbaImage& image, double sx, double sy) {
  const int w = image.width, h = image.height;
  blur_lines(image.pixels.data(), h, w, 4, 4, 4 * static_cast<int64_t>(w), blur_plan(sx, false));
  blur_lines(image.pixels.data(), w, h, 4, 4 * static_cast<int64_t>(w), 4, blur_plan(sy, false));
}

template <typename T>
void blur_planes(T* data, int64_t planes, int w, int h, double sx, double sy, bool adjoint) {
  const int64_t plane = static_cast<int64_t>(w) * h;
  // Rows of every plane are lines one after another; columns of plane k start at k·plane + x.
  const BlurPlan px = blur_plan(sx, adjoint), py = blur_plan(sy, adjoint);
  auto vertical = [&] {
    if (py.empty()) return;
    for (int64_t k = 0; k < planes; ++k) blur_lines(data + k * plane, w, h, 1, w, 1, py);
  };
  if (adjoint) vertical();
  blur_lines(data, planes * h, w, 1, 1, w, px);
  if (!adjoint) vertical();
}

template void blur_planes<float>(float*, int64_t, int, int, double, double, bool);
template void blur_planes<double>(double*, int64_t, int, int, double, double, bool);

RgbaImage run_filter(const svg::Filter& filter, const RgbaImage& source, int x0, int y0, const svg::Affine& view,
                     svg::Vec2 origin) {
  const int w = source.width, h = source.height;
  const double sx = std::hypot(view.a, view.b), sy = std::hypot(view.c, view.d);
  std::vector<Result> results;
  auto input = [&](int k, bool linear) {
    Result r;
    if (k == svg::FilterPrimitive::kSourceGraphic || k == svg::FilterPrimitive::kSourceAlpha || k < 0 ||
        k >= static_cast<int>(results.size())) {
      r.image = source;
      if (k == svg::FilterPrimitive::kSourceAlpha)
        for (size_t i = 0; i < r.image.pixels.size(); i += 4) r.image.pixels[i] = r.image.pixels[i + 1] = r.image.pixels[i + 2] = 0;
    } else {
      r = results[static_cast<size_t>(k)];
    }
    if (r.linear != linear) {
      convert_space(r.image, linear);
      r.linear = linear;
    }
    return r.image;
  };
  for (const svg::FilterPrimitive& p : filter.primitives) {
    RgbaImage img;
    img.width = w, img.height = h;
    switch (p.type) {
      case svg::FilterPrimitive::Type::GaussianBlur: {
        img = input(p.inputs.empty() ? -1 : p.inputs[0], p.linear_rgb);
        double bx = p.std_dev_x * sx, by = p.std_dev_y * sy;
        if (bx < 0.05) bx = 0;
        if (by < 0.05) by = 0;
        gaussian_blur(img, bx, by);
        break;
      }
      case svg::FilterPrimitive::Type::Offset: {
        const RgbaImage in = input(p.inputs.empty() ? -1 : p.inputs[0], p.linear_rgb);
        const svg::Vec2 d = view.apply_linear(p.offset);
        const int dx = static_cast<int>(std::trunc(d.x)), dy = static_cast<int>(std::trunc(d.y));
        img.pixels.assign(in.pixels.size(), 0.f);
        for (int y = 0; y < h; ++y) {
          const int ys = y - dy;
          if (ys < 0 || ys >= h) continue;
          for (int x = 0; x < w; ++x) {
            const int xs = x - dx;
            if (xs < 0 || xs >= w) continue;
            std::copy_n(in.pixels.data() + (static_cast<size_t>(ys) * w + xs) * 4, 4,
                        img.pixels.data() + (static_cast<size_t>(y) * w + x) * 4);
          }
        }
        break;
      }
      case svg::FilterPrimitive::Type::Flood: {
        float c[3] = {p.flood.r, p.flood.g, p.flood.b};
        if (p.linear_rgb)
          for (float& v : c) v = srgb_to_linear(v);
        const float a = p.flood.a;
        img.pixels.resize(static_cast<size_t>(w) * h * 4);
        for (size_t i = 0; i < img.pixels.size(); i += 4) {
          img.pixels[i] = c[0] * a, img.pixels[i + 1] = c[1] * a, img.pixels[i + 2] = c[2] * a, img.pixels[i + 3] = a;
        }
        break;
      }
      case svg::FilterPrimitive::Type::Composite:
      case svg::FilterPrimitive::Type::Blend: {
        const RgbaImage a = input(p.inputs.empty() ? -1 : p.inputs[0], p.linear_rgb);
        const RgbaImage b = input(p.inputs.size() < 2 ? -1 : p.inputs[1], p.linear_rgb);
        img.pixels.resize(a.pixels.size());
        const bool blend = p.type == svg::FilterPrimitive::Type::Blend;
        for (size_t i = 0; i < img.pixels.size(); i += 4) {
          if (blend) blend_pixel(p, &a.pixels[i], &b.pixels[i], &img.pixels[i]);
          else composite_pixel(p, &a.pixels[i], &b.pixels[i], &img.pixels[i]);
        }
        break;
      }
      case svg::FilterPrimitive::Type::ColorMatrix: {
        const RgbaImage a = input(p.inputs.empty() ? -1 : p.inputs[0], p.linear_rgb);
        img.pixels.resize(a.pixels.size());
        if (p.matrix.size() != 20) {
          img.pixels = a.pixels;
          break;
        }
        for (size_t i = 0; i < img.pixels.size(); i += 4) color_matrix_pixel(p.matrix, &a.pixels[i], &img.pixels[i]);
        break;
      }
      case svg::FilterPrimitive::Type::Merge: {
        img.pixels.assign(static_cast<size_t>(w) * h * 4, 0.f);
        for (int k : p.inputs) {
          const RgbaImage in = input(k, p.linear_rgb);
          for (size_t i = 0; i < img.pixels.size(); i += 4) {
            const float keep = 1 - in.pixels[i + 3];
            for (int c = 0; c < 4; ++c) img.pixels[i + c] = in.pixels[i + c] + keep * img.pixels[i + c];
          }
        }
        break;
      }
    }
    if (p.has_subregion) {
      // Pixels whose centre lies outside the subregion are transparent.
      double qx0 = 1e300, qy0 = 1e300, qx1 = -1e300, qy1 = -1e300;
      for (const svg::Vec2 c : {svg::Vec2{p.sub_x0, p.sub_y0}, svg::Vec2{p.sub_x1, p.sub_y0},
                                svg::Vec2{p.sub_x0, p.sub_y1}, svg::Vec2{p.sub_x1, p.sub_y1}}) {
        const svg::Vec2 q = view.apply(origin + c);
        qx0 = std::min(qx0, q.x), qy0 = std::min(qy0, q.y), qx1 = std::max(qx1, q.x), qy1 = std::max(qy1, q.y);
      }
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
          const double cx = x0 + x + 0.5, cy = y0 + y + 0.5;
          if (cx >= qx0 && cx < qx1 && cy >= qy0 && cy < qy1) continue;
          std::fill_n(img.pixels.data() + (static_cast<size_t>(y) * w + x) * 4, 4, 0.f);
        }
    }
    results.push_back({std::move(img), p.linear_rgb});
  }
  Result last = std::move(results.back());
  if (last.linear) convert_space(last.image, false);
  return std::move(last.image);
}

void filter_region(const svg::Scene& s, int group, double& x0, double& y0, double& x1, double& y1) {
  double b[4];
  const bool any = svg::group_points_box(s, group, b);
  x0 = b[0], y0 = b[1], x1 = b[2], y1 = b[3];
  if (!any) return;
  const int f = s.opacity_groups[static_cast<size_t>(group)].filter;
  if (f < 0) return;
  const svg::Filter& fl = s.filters[static_cast<size_t>(f)];
  x0 -= fl.grow_left, y0 -= fl.grow_top, x1 += fl.grow_right, y1 += fl.grow_bottom;
}

svg::Scene resolve_filters(const svg::Scene& scene, const RenderOptions& o) {
  svg::Scene s = scene;
  if (s.filters.empty()) return s;
  for (;;) {
    int best = -1, best_depth = -1;
    for (size_t g = 0; g < s.opacity_groups.size(); ++g) {
      const int f = s.opacity_groups[g].filter;
      if (f < 0 || f >= static_cast<int>(s.filters.size())) continue;
      const int d = nesting(s, static_cast<int>(g));
      if (d > best_depth) best = static_cast<int>(g), best_depth = d;
    }
    if (best < 0) break;
    flatten_group(s, best, o);
  }
  s.filters.clear();
  return s;
}

}  // namespace aniclipart::raster
