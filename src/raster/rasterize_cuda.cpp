// The device rasterizer on a CUDA GPU (CUDA builds only): the host side of device_pipeline.h with
// the CudaBackend, device memory from LibTorch's caching allocator (torch_cuda.h).
#include "cuda_backend.h"
#include "device_pipeline.h"
#include "rasterize_device.h"
#include "torch_cuda.h"

namespace aniclipart::raster {

template <typename T>
void rasterize_forward_cuda(const RasterLayout& layout, const T* points_host, int64_t frames, const T* colors, T* out,
                            void* stream) {
  device::CudaBackend be(stream, device::torch_cuda_allocator());
  device::device_forward(be, layout, points_host, frames, colors, out);
}

template <typename T>
void rasterize_backward_cuda(const RasterLayout& layout, const T* points_host, int64_t frames, const T* colors,
                             const T* grad_out, T* grad_points_host, T* grad_colors, void* stream) {
  device::device_backward_in_chunks(
      [&](auto&& run) {
        device::CudaBackend be(stream, device::torch_cuda_allocator());
        run(be);
      },
      layout, points_host, frames, colors, grad_out, grad_points_host, grad_colors);
}

template void rasterize_forward_cuda<float>(const RasterLayout&, const float*, int64_t, const float*, float*, void*);
template void rasterize_forward_cuda<double>(const RasterLayout&, const double*, int64_t, const double*, double*,
                                             void*);
template void rasterize_backward_cuda<float>(const RasterLayout&, const float*, int64_t, const float*, const float*,
                                             float*, float*, void*);
template void rasterize_backward_cuda<double>(const RasterLayout&, const double*, int64_t, const double*,
                                              const double*, double*, double*, void*);

}  // namespace aniclipart::raster
