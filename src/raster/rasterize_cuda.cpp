// The device rasterizer on a CUDA GPU (CUDA builds only): the host side of device_pipeline.h with
// the CudaBackend, device memory from LibTorch's caching allocator (so it counts in LibTorch's
// memory statistics and is reused between calls).
#include <c10/cuda/CUDACachingAllocator.h>

#include "cuda_backend.h"
#include "device_pipeline.h"
#include "rasterize_device.h"

namespace aniclipart::raster {
namespace {

void* torch_alloc(size_t bytes, void* stream) {
  return c10::cuda::CUDACachingAllocator::raw_alloc_with_stream(bytes, static_cast<cudaStream_t>(stream));
}
void torch_release(void* p) { c10::cuda::CUDACachingAllocator::raw_delete(p); }

device::DeviceAllocator torch_allocator() {
  device::DeviceAllocator a;
  a.alloc = torch_alloc;
  a.release = torch_release;
  return a;
}

}  // namespace

template <typename T>
void rasterize_forward_cuda(const RasterLayout& layout, const T* points_host, int64_t frames, const T* colors, T* out,
                            void* stream) {
  device::CudaBackend be(stream, torch_allocator());
  device::device_forward(be, layout, points_host, frames, colors, out);
}

template <typename T>
void rasterize_backward_cuda(const RasterLayout& layout, const T* points_host, int64_t frames, const T* colors,
                             const T* grad_out, T* grad_points_host, T* grad_colors, void* stream) {
  device::device_backward_in_chunks(
      [&](auto&& run) {
        device::CudaBackend be(stream, torch_allocator());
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
