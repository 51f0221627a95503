// The warp's device kernels run on the host: the CUDA build's code path, checked without a GPU.
#include <algorithm>

#include "host_backend.h"
#include "warp_texture_device.h"

namespace aniclipart::raster {

template <typename T>
void warp_texture_forward_emulated(const WarpGrid& g, const T* texture, const T* rest_uv, const int64_t* faces,
                                   const T* vertices, T* out, int32_t* ids) {
  device::HostBackend be;
  device::warp_forward(be, warp_batch(g, texture, rest_uv, faces, vertices), ids, out);
}

template <typename T>
void warp_texture_backward_emulated(const WarpGrid& g, const T* texture, const T* rest_uv, const int64_t* faces,
                                    const T* vertices, const int32_t* ids, const T* grad_out, T* grad_vertices,
                                    T* grad_texture) {
  if (grad_vertices) std::fill(grad_vertices, grad_vertices + g.frames * g.vertex_count * 2, T(0));
  if (grad_texture) std::fill(grad_texture, grad_texture + static_cast<int64_t>(g.tex_width) * g.tex_height * 4, T(0));
  device::HostBackend be;
  device::warp_backward(be, warp_batch(g, texture, rest_uv, faces, vertices), ids, grad_out, grad_vertices,
                        grad_texture);
}

template void warp_texture_forward_emulated<float>(const WarpGrid&, const float*, const float*, const int64_t*,
                                                   const float*, float*, int32_t*);
template void warp_texture_forward_emulated<double>(const WarpGrid&, const double*, const double*, const int64_t*,
                                                    const double*, double*, int32_t*);
template void warp_texture_backward_emulated<float>(const WarpGrid&, const float*, const float*, const int64_t*,
                                                    const float*, const int32_t*, const float*, float*, float*);
template void warp_texture_backward_emulated<double>(const WarpGrid&, const double*, const double*, const int64_t*,
                                                     const double*, const int32_t*, const double*, double*, double*);

}  // namespace aniclipart::raster
