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

at::Tensor scene_points(const svg::Scene& scene, const svg::Affine& view, at::ScalarType dtype) {
  std::vector<double> v = scene_point_values<double>(scene, view);
  const int64_t n = static_cast<int64_t>(v.size() / 2);
  return at::from_blob(v.data(), {n, 2}, at::kDouble).to(dtype, /*non_blocking=*/false, /*copy=*/true);
}

at::Tensor layer_colors(const svg::Scene& scene, const RasterLayout& layout, at::ScalarType dtype) {
  std::vector<double> v = layer_color_values<double>(scene, layout);
  const int64_t n = static_cast<int64_t>(layout.layers.size());
  return at::from_blob(v.data(), {n, 4}, at::kDouble).to(dtype, /*non_blocking=*/false, /*copy=*/true);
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
  use_aten_threads();
  check_inputs(layout, points, colors);
  // Without autograd there is no graph to keep the layout for: no copy.
  if (!torch::autograd::GradMode::is_enabled() || !(points.requires_grad() || colors.requires_grad()))
    return RasterizeFunction::run_forward(&layout, points, colors);
  return RasterizeFunction::apply(&layout, points, colors);  // the graph keeps a copy of the layout
}

}  // namespace aniclipart::raster
