// The device rasterizer's kernels run on the host: the same code path as the CUDA build, checked
// without a GPU.
#include "device_pipeline.h"
#include "host_backend.h"
#include "rasterize_device.h"

namespace aniclipart::raster {

template <typename T>
void rasterize_forward_emulated(const RasterLayout& layout, const T* points, int64_t frames, const T* colors,
                                T* out) {
  device::HostBackend be;
  device::device_forward(be, layout, points, frames, colors, out);
}

template <typename T>
void rasterize_backward_emulated(const RasterLayout& layout, const T* points, int64_t frames, const T* colors,
                                 const T* grad_out, T* grad_points, T* grad_colors, size_t tape_budget) {
  device::device_backward_in_chunks(
      [](auto&& run) {
        device::HostBackend be;
        run(be);
      },
      layout, points, frames, colors, grad_out, grad_points, grad_colors, tape_budget);
}

template void rasterize_forward_emulated<float>(const RasterLayout&, const float*, int64_t, const float*, float*);
template void rasterize_forward_emulated<double>(const RasterLayout&, const double*, int64_t, const double*, double*);
template void rasterize_backward_emulated<float>(const RasterLayout&, const float*, int64_t, const float*,
                                                 const float*, float*, float*, size_t);
template void rasterize_backward_emulated<double>(const RasterLayout&, const double*, int64_t, const double*,
                                                  const double*, double*, double*, size_t);

}  // namespace aniclipart::raster
