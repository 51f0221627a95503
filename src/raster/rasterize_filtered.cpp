#include "aniclipart/raster/rasterize_filtered.h"

#include <ATen/ATen.h>
#include <torch/csrc/autograd/custom_function.h>

#include <algorithm>
#include <cmath>

#include "aniclipart/core/error.h"
#include "aniclipart/raster/filters.h"
#include "aniclipart/raster/rasterize.h"

namespace aniclipart::raster {
namespace {

// The top-level filtered group path i belongs to, or -1.
int top_filter_group(const svg::Scene& s, size_t i) {
  int g = s.paths[i].opacity_group, last = -1;
  for (int guard = 0; g >= 0 && guard < 100000; g = s.opacity_groups[static_cast<size_t>(g)].parent, ++guard) last = g;
  if (last >= 0 && s.opacity_groups[static_cast<size_t>(last)].filter >= 0) return last;
  return -1;
}

svg::Scene slice(const svg::Scene& s, size_t begin, size_t end, int root) {
  svg::Scene out;
  out.width = s.width, out.height = s.height;
  out.opacity_groups = s.opacity_groups;
  for (svg::OpacityGroup& g : out.opacity_groups) g.filter = -1;  // nested filters: drawn unfiltered here
  if (root >= 0) {
    out.opacity_groups[static_cast<size_t>(root)].opacity = 1;
    out.opacity_groups[static_cast<size_t>(root)].parent = -1;
  }
  out.paths.assign(s.paths.begin() + static_cast<std::ptrdiff_t>(begin), s.paths.begin() + static_cast<std::ptrdiff_t>(end));
  return out;
}

// --- filter primitives on [F, 4, H, W] premultiplied tensors ---

at::Tensor to_space(const at::Tensor& x, bool to_linear) {
  const at::Tensor a = x.narrow(1, 3, 1);
  const at::Tensor safe = at::where(a > 0, a, at::ones_like(a));
  const at::Tensor c = (x.narrow(1, 0, 3) / safe).clamp(0, 1);
  at::Tensor conv;
  if (to_linear) {
    conv = at::where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055).clamp_min(1e-12).pow(2.4));
  } else {
    conv = at::where(c <= 0.0031308, c * 12.92, 1.055 * c.clamp_min(1e-12).pow(1 / 2.4) - 0.055);
  }
  return at::cat({conv * a, a}, 1);
}

// The blur as an autograd Function over the CPU passes of the plain renderer (raster/filters.h):
// forward blurs the [F, 4, H, W] image, backward applies the transposed passes to the gradient
// (the blur is linear, so that is its exact derivative). CUDA tensors are blurred on the host.
struct BlurFunction : torch::autograd::Function<BlurFunction> {
  static at::Tensor apply_passes(const at::Tensor& x, double sx, double sy, bool adjoint) {
    at::Tensor y = x.to(at::kCPU).contiguous().clone();
    const int h = static_cast<int>(y.size(2)), w = static_cast<int>(y.size(3));
    const int64_t planes = y.size(0) * y.size(1);
    if (y.scalar_type() == at::kDouble) blur_planes(y.data_ptr<double>(), planes, w, h, sx, sy, adjoint);
    else blur_planes(y.data_ptr<float>(), planes, w, h, sx, sy, adjoint);
    return y.to(x.device());
  }
  static at::Tensor forward(torch::autograd::AutogradContext* ctx, const at::Tensor& x, double sx, double sy) {
    ctx->saved_data["sx"] = sx;
    ctx->saved_data["sy"] = sy;
    return apply_passes(x, sx, sy, false);
  }
  static torch::autograd::variable_list backward(torch::autograd::AutogradContext* ctx,
                                                 torch::autograd::variable_list grad) {
    const double sx = ctx->saved_data["sx"].toDouble(), sy = ctx->saved_data["sy"].toDouble();
    return {apply_passes(grad[0], sx, sy, true), at::Tensor(), at::Tensor()};
  }
};

at::Tensor shift(const at::Tensor& x, int dx, int dy) {
  const int64_t h = x.size(2), w = x.size(3);
  if (std::abs(dx) >= w || std::abs(dy) >= h) return at::zeros_like(x);
  at::Tensor p = at::constant_pad_nd(x, {std::max(dx, 0), std::max(-dx, 0), std::max(dy, 0), std::max(-dy, 0)});
  return p.narrow(3, std::max(-dx, 0), w).narrow(2, std::max(-dy, 0), h);
}

at::Tensor unpremultiply(const at::Tensor& x) {
  const at::Tensor a = x.narrow(1, 3, 1);
  return x.narrow(1, 0, 3) / at::where(a > 0, a, at::ones_like(a));
}

// feBlend's B(Cb, Cs) on un-premultiplied [1, 3, H, W] colours (filters.cpp has the per-pixel form).
at::Tensor lum(const at::Tensor& c) {
  return 0.3 * c.narrow(1, 0, 1) + 0.59 * c.narrow(1, 1, 1) + 0.11 * c.narrow(1, 2, 1);
}
at::Tensor clip_color(at::Tensor c) {
  const at::Tensor l = lum(c), n = std::get<0>(c.min(1, true)), x = std::get<0>(c.max(1, true));
  const at::Tensor low = (n < 0) & (l - n > 0), high = (x > 1) & (x - l > 0);
  c = at::where(low, l + (c - l) * l / at::where(low, l - n, at::ones_like(l)), c);
  return at::where(high, l + (c - l) * (1 - l) / at::where(high, x - l, at::ones_like(l)), c);
}
at::Tensor set_lum(const at::Tensor& c, const at::Tensor& l) { return clip_color(c + (l - lum(c))); }
at::Tensor sat(const at::Tensor& c) { return std::get<0>(c.max(1, true)) - std::get<0>(c.min(1, true)); }
at::Tensor set_sat(const at::Tensor& c, const at::Tensor& s) {
  const at::Tensor n = std::get<0>(c.min(1, true)), x = std::get<0>(c.max(1, true));
  const at::Tensor spread = x > n;
  return at::where(spread, (c - n) * s / at::where(spread, x - n, at::ones_like(x)), at::zeros_like(c));
}

at::Tensor blend_function(svg::FilterPrimitive::BlendMode m, const at::Tensor& b, const at::Tensor& s) {
  using B = svg::FilterPrimitive::BlendMode;
  auto hard_light = [](const at::Tensor& bb, const at::Tensor& ss) {
    return at::where(ss <= 0.5, bb * 2 * ss, bb + (2 * ss - 1) - bb * (2 * ss - 1));
  };
  switch (m) {
    case B::Normal: return s;
    case B::Multiply: return b * s;
    case B::Screen: return b + s - b * s;
    case B::Darken: return at::minimum(b, s);
    case B::Lighten: return at::maximum(b, s);
    case B::Overlay: return hard_light(s, b);
    case B::ColorDodge:
      return at::where(b == 0, at::zeros_like(b),
                       at::where(s >= 1, at::ones_like(b), (b / (1 - s).clamp_min(1e-12)).clamp_max(1)));
    case B::ColorBurn:
      return at::where(b >= 1, at::ones_like(b),
                       at::where(s <= 0, at::zeros_like(b), 1 - ((1 - b) / s.clamp_min(1e-12)).clamp_max(1)));
    case B::HardLight: return hard_light(b, s);
    case B::SoftLight: {
      const at::Tensor d = at::where(b <= 0.25, ((16 * b - 12) * b + 4) * b, b.clamp_min(0).sqrt());
      return at::where(s <= 0.5, b - (1 - 2 * s) * b * (1 - b), b + (2 * s - 1) * (d - b));
    }
    case B::Difference: return (b - s).abs();
    case B::Exclusion: return b + s - 2 * b * s;
    case B::Hue: return set_lum(set_sat(s, sat(b)), lum(b));
    case B::Saturation: return set_lum(set_sat(b, sat(s)), lum(b));
    case B::Color: return set_lum(s, lum(b));
    case B::Luminosity: return set_lum(b, lum(s));
  }
  return s;
}

// feComposite, feBlend and feColorMatrix on [1, 4, H, W] premultiplied images (the plain
// renderer's per-pixel formulas, filters.cpp).
at::Tensor composite(const svg::FilterPrimitive& p, const at::Tensor& i1, const at::Tensor& i2) {
  using Op = svg::FilterPrimitive::Operator;
  const at::Tensor a1 = i1.narrow(1, 3, 1), a2 = i2.narrow(1, 3, 1);
  switch (p.composite) {
    case Op::Over: return i1 + i2 * (1 - a1);
    case Op::In: return i1 * a2;
    case Op::Out: return i1 * (1 - a2);
    case Op::Atop: return i1 * a2 + i2 * (1 - a1);
    case Op::Xor: return i1 * (1 - a2) + i2 * (1 - a1);
    case Op::Arithmetic: {
      const at::Tensor r = (p.k1 * i1 * i2 + p.k2 * i1 + p.k3 * i2 + p.k4).clamp(0, 1);
      const at::Tensor a = r.narrow(1, 3, 1);
      return at::cat({at::minimum(r.narrow(1, 0, 3), a), a}, 1);
    }
  }
  return i1;
}

at::Tensor blend(const svg::FilterPrimitive& p, const at::Tensor& s, const at::Tensor& b) {
  const at::Tensor as = s.narrow(1, 3, 1), ab = b.narrow(1, 3, 1);
  const at::Tensor rgb = s.narrow(1, 0, 3) * (1 - ab) + b.narrow(1, 0, 3) * (1 - as) +
                         as * ab * blend_function(p.blend, unpremultiply(b), unpremultiply(s));
  return at::cat({rgb, as + ab - as * ab}, 1);
}

at::Tensor color_matrix(const std::vector<double>& m, const at::Tensor& x) {
  if (m.size() != 20) return x;
  const at::Tensor c = at::cat({unpremultiply(x), x.narrow(1, 3, 1)}, 1);  // [1, 4, H, W]
  std::vector<at::Tensor> rows;
  for (int i = 0; i < 4; ++i)
    rows.push_back((m[5 * i] * c.narrow(1, 0, 1) + m[5 * i + 1] * c.narrow(1, 1, 1) + m[5 * i + 2] * c.narrow(1, 2, 1) +
                    m[5 * i + 3] * c.narrow(1, 3, 1) + m[5 * i + 4])
                       .clamp(0, 1));
  const at::Tensor a = rows[3];
  return at::cat({rows[0] * a, rows[1] * a, rows[2] * a, a}, 1);
}

// Ones inside each frame's box [x0, x1) × [y0, y1) of pixel centres (output pixels): boxes is
// F × 4 doubles; returns [F, 1, H, W].
at::Tensor box_masks(int64_t h, int64_t w, const std::vector<double>& boxes, const at::TensorOptions& o) {
  const int64_t f = static_cast<int64_t>(boxes.size() / 4);
  at::Tensor b = at::from_blob(const_cast<double*>(boxes.data()), {f, 4}, at::kDouble).clone();
  const at::Tensor xs = (at::arange(w, at::kDouble) + 0.5).reshape({1, w}), ys = (at::arange(h, at::kDouble) + 0.5).reshape({1, h});
  const at::Tensor mx = (xs >= b.select(1, 0).unsqueeze(1)) & (xs < b.select(1, 2).unsqueeze(1));  // F, W
  const at::Tensor my = (ys >= b.select(1, 1).unsqueeze(1)) & (ys < b.select(1, 3).unsqueeze(1));  // F, H
  return (my.unsqueeze(2) & mx.unsqueeze(1)).unsqueeze(1).to(o.dtype()).to(o.device());
}

// Runs the filter on the stage images src [F, 4, H, W] (premultiplied sRGB) of all frames at
// once; regions: F × 4 canvas-pixel boxes (x0, y0, x1, y1), one per frame (subregions are
// relative to each frame's region).
at::Tensor run(const svg::Filter& f, const at::Tensor& src, const svg::Affine& view, const std::vector<double>& regions) {
  const double sx = std::hypot(view.a, view.b), sy = std::hypot(view.c, view.d);
  const int64_t h = src.size(2), w = src.size(3);
  struct R {
    at::Tensor img;
    bool linear;
  };
  std::vector<R> results;
  const at::Tensor alpha_only = at::cat({at::zeros_like(src.narrow(1, 0, 3)), src.narrow(1, 3, 1)}, 1);
  auto input = [&](int k, bool linear) {
    R r{src, false};
    if (k == svg::FilterPrimitive::kSourceAlpha) r = {alpha_only, linear};  // no colour: either space
    else if (k >= 0 && k < static_cast<int>(results.size())) r = results[static_cast<size_t>(k)];
    if (r.linear != linear) r.img = to_space(r.img, linear);
    return r.img;
  };
  for (const svg::FilterPrimitive& p : f.primitives) {
    at::Tensor img;
    switch (p.type) {
      case svg::FilterPrimitive::Type::GaussianBlur: {
        double bx = p.std_dev_x * sx, by = p.std_dev_y * sy;
        if (bx < 0.05) bx = 0;
        if (by < 0.05) by = 0;
        img = BlurFunction::apply(input(p.inputs.empty() ? -1 : p.inputs[0], p.linear_rgb), bx, by);
        break;
      }
      case svg::FilterPrimitive::Type::Offset: {
        const svg::Vec2 d = view.apply_linear(p.offset);
        img = shift(input(p.inputs.empty() ? -1 : p.inputs[0], p.linear_rgb), static_cast<int>(std::trunc(d.x)),
                    static_cast<int>(std::trunc(d.y)));
        break;
      }
      case svg::FilterPrimitive::Type::Flood: {
        double c[3] = {p.flood.r, p.flood.g, p.flood.b};
        if (p.linear_rgb)
          for (double& v : c) v = v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4);
        const double a = p.flood.a;
        img = at::tensor({c[0] * a, c[1] * a, c[2] * a, a}, src.options()).reshape({1, 4, 1, 1}).expand({src.size(0), 4, h, w});
        break;
      }
      case svg::FilterPrimitive::Type::Composite:
      case svg::FilterPrimitive::Type::Blend: {
        const at::Tensor a = input(p.inputs.empty() ? -1 : p.inputs[0], p.linear_rgb);
        const at::Tensor b = input(p.inputs.size() < 2 ? -1 : p.inputs[1], p.linear_rgb);
        img = p.type == svg::FilterPrimitive::Type::Blend ? blend(p, a, b) : composite(p, a, b);
        break;
      }
      case svg::FilterPrimitive::Type::ColorMatrix:
        img = color_matrix(p.matrix, input(p.inputs.empty() ? -1 : p.inputs[0], p.linear_rgb));
        break;
      case svg::FilterPrimitive::Type::Merge: {
        img = at::zeros_like(src);
        for (int k : p.inputs) {
          const at::Tensor in = input(k, p.linear_rgb);
          img = in + (1 - in.narrow(1, 3, 1)) * img;
        }
        break;
      }
    }
    if (p.has_subregion) {
      std::vector<double> boxes;
      for (size_t k = 0; k + 3 < regions.size(); k += 4) {
        double qx0 = 1e300, qy0 = 1e300, qx1 = -1e300, qy1 = -1e300;
        for (const svg::Vec2 c : {svg::Vec2{p.sub_x0, p.sub_y0}, svg::Vec2{p.sub_x1, p.sub_y0},
                                  svg::Vec2{p.sub_x0, p.sub_y1}, svg::Vec2{p.sub_x1, p.sub_y1}}) {
          const svg::Vec2 q = view.apply(svg::Vec2{regions[k], regions[k + 1]} + c);
          qx0 = std::min(qx0, q.x), qy0 = std::min(qy0, q.y), qx1 = std::max(qx1, q.x), qy1 = std::max(qy1, q.y);
        }
        boxes.insert(boxes.end(), {qx0, qy0, qx1, qy1});
      }
      img = img * box_masks(h, w, boxes, src.options());
    }
    results.push_back({img, p.linear_rgb});
  }
  R last = results.back();
  at::Tensor out = last.linear ? to_space(last.img, false) : last.img;
  // The filter regions (output pixels, whole pixels as the plain renderer).
  std::vector<double> boxes;
  for (size_t k = 0; k + 3 < regions.size(); k += 4) {
    const double rx0 = regions[k], ry0 = regions[k + 1], rx1 = regions[k + 2], ry1 = regions[k + 3];
    double bx0 = 1e300, by0 = 1e300, bx1 = -1e300, by1 = -1e300;
    for (const svg::Vec2 c : {svg::Vec2{rx0, ry0}, svg::Vec2{rx1, ry0}, svg::Vec2{rx0, ry1}, svg::Vec2{rx1, ry1}}) {
      const svg::Vec2 q = view.apply(c);
      bx0 = std::min(bx0, q.x), by0 = std::min(by0, q.y), bx1 = std::max(bx1, q.x), by1 = std::max(by1, q.y);
    }
    boxes.insert(boxes.end(), {std::floor(bx0), std::floor(by0), std::ceil(bx1), std::ceil(by1)});
  }
  return out * box_masks(h, w, boxes, src.options());
}

}  // namespace

FilteredLayout make_filtered_layout(const svg::Scene& scene, const RenderOptions& o) {
  FilteredLayout L;
  L.width = o.width, L.height = o.height, L.view = o.view;
  for (const svg::OpacityGroup& g : scene.opacity_groups)
    if (g.filter >= 0 && g.parent >= 0) {
      L.warnings.push_back("filter '" + scene.filters[static_cast<size_t>(g.filter)].id +
                           "' inside a composited group: drawn unfiltered by the differentiable renderer");
      break;
    }
  int64_t point = 0;
  size_t i = 0;
  bool first = true;
  while (i < scene.paths.size() || first) {
    const int g = i < scene.paths.size() ? top_filter_group(scene, i) : -1;
    size_t j = i;
    while (j < scene.paths.size() && top_filter_group(scene, j) == g) ++j;
    FilterStage st;
    const svg::Scene part = slice(scene, i, j, g);
    RenderOptions so = o;
    if (!first) so.background = svg::Rgba{0, 0, 0, 0};
    st.layout = make_layout(part, so);
    st.colors = layer_colors(part, st.layout, at::kFloat);
    st.point_first = point;
    st.point_count = st.layout.point_count;
    if (g >= 0) {
      st.filtered = true;
      st.filter = scene.filters[static_cast<size_t>(scene.opacity_groups[static_cast<size_t>(g)].filter)];
      st.opacity = scene.opacity_groups[static_cast<size_t>(g)].opacity;
    }
    point += st.point_count;
    L.stages.push_back(std::move(st));
    first = false;
    if (j == i) break;
    i = j;
  }
  L.point_count = point;
  return L;
}

at::Tensor rasterize_filtered(const FilteredLayout& L, const at::Tensor& points) {
  ANICLIPART_CHECK(points.dim() == 3 && points.size(1) == L.point_count && points.size(2) == 2 &&
                       (points.scalar_type() == at::kFloat || points.scalar_type() == at::kDouble),
                   "points must be float32 or float64 of shape [F, ", L.point_count, ", 2], got ", points.sizes());
  at::Tensor out;
  const svg::Affine back = std::fabs(L.view.det()) > 1e-300 ? L.view.inverse() : svg::Affine{};
  for (const FilterStage& st : L.stages) {
    const at::Tensor pts = points.narrow(1, st.point_first, st.point_count).contiguous();
    at::Tensor img = rasterize(st.layout, pts, st.colors.to(points.options()));  // F, H, W, 4
    if (st.filtered && st.point_count > 0) {
      // Each frame's region: the control-point box (back in canvas pixels) grown by the margins.
      const at::Tensor canvas = pts.detach().to(at::kCPU, at::kDouble).contiguous();
      std::vector<double> regions;
      for (int64_t f = 0; f < img.size(0); ++f) {
        const double* v = canvas.data_ptr<double>() + f * st.point_count * 2;
        double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
        for (int64_t k = 0; k < st.point_count; ++k) {
          const svg::Vec2 c = back.apply({v[2 * k], v[2 * k + 1]});
          x0 = std::min(x0, c.x), y0 = std::min(y0, c.y), x1 = std::max(x1, c.x), y1 = std::max(y1, c.y);
        }
        regions.insert(regions.end(), {x0 - st.filter.grow_left, y0 - st.filter.grow_top, x1 + st.filter.grow_right,
                                       y1 + st.filter.grow_bottom});
      }
      img = run(st.filter, img.permute({0, 3, 1, 2}).contiguous(), L.view, regions).permute({0, 2, 3, 1}) * st.opacity;
    }
    out = out.defined() ? img + (1 - img.narrow(3, 3, 1)) * out : img;
  }
  return out;
}

}  // namespace aniclipart::raster
