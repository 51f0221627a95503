// raster::rasterize: the torch adapter (checks, allocation, autograd) over the CPU kernels and, in
// CUDA builds, the device kernels for CUDA tensors.
#include "aniclipart/raster/rasterize.h"

#include <ATen/ATen.h>
#include <ATen/Parallel.h>
#include <torch/csrc/autograd/custom_function.h>

#include <cmath>

#include "aniclipart/core/error.h"
#include "rasterize_cpu.h"
#include "rasterize_device.h"

#ifdef ANICLIPART_WITH_CUDA
#include <c10/cuda/CUDAGuard.h>

#include "torch_cuda.h"
#endif

namespace aniclipart::raster {

RasterLayout make_layout(const svg::Scene& scene, const RenderOptions& o) {
  ANICLIPART_CHECK(o.width > 0 && o.height > 0 && o.width <= 16384 && o.height <= 16384,
                   "output size must be in 1..16384 per side, got ", o.width, "x", o.height);
  ANICLIPART_CHECK(o.tolerance > 0, "tolerance must be positive");
  RasterLayout L;
  L.width = o.width;
  L.height = o.height;
  L.tolerance = o.tolerance;
  L.background = o.background;
  for (const auto& g : scene.opacity_groups) L.groups.push_back({g.opacity, g.parent, g.role, false});
  const int ng = static_cast<int>(L.groups.size());
  for (int i = 0; i < ng; ++i) {  // parent links in range and acyclic
    int steps = 0;
    for (int g = i; g >= 0; g = L.groups[g].parent) {
      ANICLIPART_CHECK(g < ng && ++steps <= ng, "opacity group ", i, " has an invalid or cyclic parent chain");
    }
  }
  for (const auto& g : scene.opacity_groups)
    if (g.role != svg::OpacityGroup::Role::Content) {
      ANICLIPART_CHECK(g.parent >= 0 && !L.groups[g.parent].has_mask,
                       "a mask group needs a parent group with no other mask (group \"", g.id, "\")");
      L.groups[g.parent].has_mask = true;
    }
  const double scale = std::sqrt(std::fabs(o.view.det()));
  int64_t next = 0;
  for (size_t pi = 0; pi < scene.paths.size(); ++pi) {
    const svg::Path& p = scene.paths[pi];
    std::vector<ContourSpan> spans;
    for (const auto& c : p.contours) {
      spans.push_back({next, static_cast<int64_t>(c.points.size()), c.closed});
      next += static_cast<int64_t>(c.points.size());
    }
    L.paths.push_back(std::move(spans));
    const bool fill = p.fill.visible() && !p.contours.empty();
    const bool stroke = p.stroke.visible() && p.stroke_style.width > 0 && !p.contours.empty();
    int group = p.opacity_group;
    if (fill && stroke && p.opacity < 1) {
      L.groups.push_back({p.opacity, group, svg::OpacityGroup::Role::Content, false});
      group = static_cast<int>(L.groups.size()) - 1;
    }
    auto add = [&](bool is_stroke) {
      LayerSpec s;
      s.path = static_cast<int>(pi);
      s.stroke = is_stroke;
      s.group = group;
      s.fill_rule = p.fill_rule;
      const svg::Paint& paint = is_stroke ? p.stroke : p.fill;
      s.paint = paint;
      s.gradient = paint.kind == svg::Paint::Kind::Gradient;
      if (s.gradient) s.paint.gradient.to_canvas = o.view * paint.gradient.to_canvas;
      if (is_stroke) {
        s.stroke_style = p.stroke_style;
        s.stroke_style.width *= scale;
        for (double& d : s.stroke_style.dashes) d *= scale;
        s.stroke_style.dash_offset *= scale;
      }
      L.layers.push_back(std::move(s));
    };
    if (fill) add(false);
    if (stroke) add(true);
  }
  L.point_count = next;
  return L;
}

at::Tensor scene_points(const svg::Scene& scene, const svg::Affine& view, at::ScalarType dtype) {
  int64_t n = 0;
  for (const auto& p : scene.paths) n += static_cast<int64_t>(p.point_count());
  at::Tensor pts = at::empty({n, 2}, at::kDouble);
  double* d = pts.data_ptr<double>();
  for (const auto& p : scene.paths)
    for (const auto& c : p.contours)
      for (const auto& v : c.points) {
        const svg::Vec2 q = view.apply(v);
        *d++ = q.x;
        *d++ = q.y;
      }
  return pts.to(dtype);
}

at::Tensor layer_colors(const svg::Scene& scene, const RasterLayout& layout, at::ScalarType dtype) {
  at::Tensor c = at::empty({static_cast<int64_t>(layout.layers.size()), 4}, at::kDouble);
  double* d = c.data_ptr<double>();
  for (const auto& l : layout.layers) {
    const svg::Path& p = scene.paths[l.path];
    const svg::Paint& paint = l.stroke ? p.stroke : p.fill;
    // Element opacity is folded in unless the element became its own opacity group.
    const bool own_group = p.fill.visible() && p.stroke.visible() && p.stroke_style.width > 0 && p.opacity < 1;
    const double op = paint.opacity * (own_group ? 1.0 : p.opacity);
    if (l.gradient) {
      d[0] = d[1] = d[2] = 1;
      d[3] = op;
    } else {
      d[0] = paint.color.r, d[1] = paint.color.g, d[2] = paint.color.b;
      d[3] = paint.color.a * op;
    }
    d += 4;
  }
  return c.to(dtype);
}

namespace {

void check_inputs(const RasterLayout& layout, const at::Tensor& points, const at::Tensor& colors) {
  ANICLIPART_CHECK(points.dim() == 3 && points.size(1) == layout.point_count && points.size(2) == 2,
                   "points must have shape [F, ", layout.point_count, ", 2], got ", points.sizes());
  ANICLIPART_CHECK(colors.dim() == 2 && colors.size(0) == static_cast<int64_t>(layout.layers.size()) &&
                       colors.size(1) == 4,
                   "colors must have shape [", layout.layers.size(), ", 4], got ", colors.sizes());
  ANICLIPART_CHECK(points.scalar_type() == colors.scalar_type() &&
                       (points.scalar_type() == at::kFloat || points.scalar_type() == at::kDouble),
                   "points and colors must both be float32 or both float64");
  ANICLIPART_CHECK(points.device() == colors.device(), "points and colors must be on the same device, got ",
                   points.device(), " and ", colors.device());
  ANICLIPART_CHECK(points.device().is_cpu() || (points.device().is_cuda() && has_cuda_kernels()),
                   "points and colors must be CPU tensors", has_cuda_kernels() ? " or CUDA tensors" : "",
                   " (this build has ", has_cuda_kernels() ? "CPU and CUDA" : "CPU", " kernels), got ",
                   points.device());
}

// A copy of the layout owned by the autograd graph (a capsule in the context's saved data), so that
// the backward never depends on the caller keeping its layout alive (Python callers build layouts as
// temporaries).
struct LayoutHolder : torch::CustomClassHolder {
  explicit LayoutHolder(const RasterLayout& l) : layout(l) {}
  RasterLayout layout;
};

class RasterizeFunction : public torch::autograd::Function<RasterizeFunction> {
 public:
  // The forward computation: [F, H, W, 4] premultiplied.
  static at::Tensor run_forward(const RasterLayout* layout, at::Tensor points, at::Tensor colors) {
    points = points.contiguous();
    colors = colors.contiguous();
    const int64_t F = points.size(0);
    at::Tensor out = at::empty({F, layout->height, layout->width, 4}, points.options());
#ifdef ANICLIPART_WITH_CUDA
    if (points.is_cuda()) {
      const c10::cuda::CUDAGuard guard(points.device());
      const at::Tensor host = points.to(at::kCPU).contiguous();  // the geometry is built on the host
      AT_DISPATCH_FLOATING_TYPES(points.scalar_type(), "rasterize_forward_cuda", [&] {
        rasterize_forward_cuda<scalar_t>(*layout, host.data_ptr<scalar_t>(), F, colors.data_ptr<scalar_t>(),
                                         out.data_ptr<scalar_t>(), device::current_cuda_stream(points));
      });
      return out;
    }
#endif
    AT_DISPATCH_FLOATING_TYPES(points.scalar_type(), "rasterize_forward", [&] {
      const int64_t stride_p = points.size(1) * 2, stride_o = static_cast<int64_t>(layout->height) * layout->width * 4;
      at::parallel_for(0, F, 1, [&](int64_t b, int64_t e) {
        for (int64_t f = b; f < e; ++f)
          rasterize_forward_cpu<scalar_t>(*layout, points.data_ptr<scalar_t>() + f * stride_p,
                                          colors.data_ptr<scalar_t>(), out.data_ptr<scalar_t>() + f * stride_o);
      });
    });
    return out;
  }

  static at::Tensor forward(torch::autograd::AutogradContext* ctx, const RasterLayout* layout, at::Tensor points,
                            at::Tensor colors) {
    ctx->saved_data["layout"] = c10::IValue::make_capsule(c10::make_intrusive<LayoutHolder>(*layout));
    points = points.contiguous();
    colors = colors.contiguous();
    ctx->save_for_backward({points, colors});
    return run_forward(layout, points, colors);
  }

  static torch::autograd::variable_list backward(torch::autograd::AutogradContext* ctx,
                                                 torch::autograd::variable_list grads) {
    const c10::intrusive_ptr<torch::CustomClassHolder> capsule = ctx->saved_data["layout"].toCapsule();
    const RasterLayout* layout = &static_cast<const LayoutHolder*>(capsule.get())->layout;
    const auto saved = ctx->get_saved_variables();
    const at::Tensor& points = saved[0];
    const at::Tensor& colors = saved[1];
    at::Tensor g = grads[0].contiguous();
    const int64_t F = points.size(0);
    at::Tensor gc_frames = at::zeros({F, colors.size(0), 4}, colors.options());
#ifdef ANICLIPART_WITH_CUDA
    if (points.is_cuda()) {
      const c10::cuda::CUDAGuard guard(points.device());
      const at::Tensor host = points.to(at::kCPU).contiguous();
      at::Tensor gp_host = at::zeros_like(host);
      AT_DISPATCH_FLOATING_TYPES(points.scalar_type(), "rasterize_backward_cuda", [&] {
        rasterize_backward_cuda<scalar_t>(*layout, host.data_ptr<scalar_t>(), F, colors.data_ptr<scalar_t>(),
                                          g.data_ptr<scalar_t>(), gp_host.data_ptr<scalar_t>(),
                                          gc_frames.data_ptr<scalar_t>(), device::current_cuda_stream(points));
      });
      return {at::Tensor(), gp_host.to(points.device()), gc_frames.sum(0)};
    }
#endif
    at::Tensor gp = at::zeros_like(points);
    AT_DISPATCH_FLOATING_TYPES(points.scalar_type(), "rasterize_backward", [&] {
      const int64_t stride_p = points.size(1) * 2, stride_o = static_cast<int64_t>(layout->height) * layout->width * 4;
      const int64_t stride_c = colors.size(0) * 4;
      at::parallel_for(0, F, 1, [&](int64_t b, int64_t e) {
        for (int64_t f = b; f < e; ++f)
          rasterize_backward_cpu<scalar_t>(*layout, points.data_ptr<scalar_t>() + f * stride_p,
                                           colors.data_ptr<scalar_t>(), g.data_ptr<scalar_t>() + f * stride_o,
                                           gp.data_ptr<scalar_t>() + f * stride_p,
                                           gc_frames.data_ptr<scalar_t>() + f * stride_c);
      });
    });
    return {at::Tensor(), gp, gc_frames.sum(0)};
  }
};

}  // namespace

bool has_cuda_kernels() {
#ifdef ANICLIPART_WITH_CUDA
  return true;
#else
  return false;
#endif
}

at::Tensor rasterize(const RasterLayout& layout, const at::Tensor& points, const at::Tensor& colors) {
  check_inputs(layout, points, colors);
  // Without autograd there is no graph to keep the layout for: no copy.
  if (!torch::autograd::GradMode::is_enabled() || !(points.requires_grad() || colors.requires_grad()))
    return RasterizeFunction::run_forward(&layout, points, colors);
  return RasterizeFunction::apply(&layout, points, colors);  // the graph keeps a copy of the layout
}

}  // namespace aniclipart::raster
