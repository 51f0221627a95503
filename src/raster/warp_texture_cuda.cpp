// raster::warp_texture's device kernels on a CUDA GPU (CUDA builds only).
#include "cuda_backend.h"
#include "torch_cuda.h"
#include "warp_texture_device.h"

namespace aniclipart::raster {

template <typename T>
void warp_texture_forward_cuda(const WarpGrid& g, const T* texture, const T* rest_uv, const int64_t* faces,
                               const T* vertices, T* out, int32_t* ids, void* stream) {
  device::CudaBackend be(stream, device::torch_cuda_allocator());
  device::warp_forward(be, warp_batch(g, texture, rest_uv, faces, vertices), ids, out);
}

template <typename T>
void warp_texture_backward_cuda(const WarpGrid& g, const T* texture, const T* rest_uv, const int64_t* faces,
                                const T* vertices, const int32_t* ids, const T* grad_out, T* grad_vertices,
                                T* grad_texture, void* stream) {
  device::CudaBackend be(stream, device::torch_cuda_allocator());
  device::warp_backward(be, warp_batch(g, texture, rest_uv, faces, vertices), ids, grad_out, grad_vertices,
                        grad_texture);
}

template void warp_texture_forward_cuda<float>(const WarpGrid&, const float*, const float*, const int64_t*,
                                               const float*, float*, int32_t*, void*);
template void warp_texture_forward_cuda<double>(const WarpGrid&, const double*, const double*, const int64_t*,
                                                const double*, double*, int32_t*, void*);
template void warp_texture_backward_cuda<float>(const WarpGrid&, const float*, const float*, const int64_t*,
                                                const float*, const int32_t*, const float*, float*, float*, void*);
template void warp_texture_backward_cuda<double>(const WarpGrid&, const double*, const double*, const int64_t*,
                                                 const double*, const int32_t*, const double*, double*, double*,
                                                 void*);

}  // namespace aniclipart::raster
