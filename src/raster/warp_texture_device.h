// Entry points of raster::warp_texture's device kernels (warp_device_kernels.h), all frames at once.
// Arguments as warp_texture_cpu.h; results equal the CPU kernels'.
#pragma once

#include <cstdint>

#include "warp_device_kernels.h"
#include "warp_texture_cpu.h"

namespace aniclipart::raster {

/// The kernels' view of a warp: `g`'s sizes and the arrays (backend memory).
template <typename T>
device::WarpBatch<T> warp_batch(const WarpGrid& g, const T* texture, const T* rest_uv, const int64_t* faces,
                                const T* vertices) {
  device::WarpBatch<T> b;
  b.width = g.width, b.height = g.height, b.tex_width = g.tex_width, b.tex_height = g.tex_height;
  b.output_scale = static_cast<T>(g.output_scale);
  b.vertex_count = g.vertex_count, b.face_count = g.face_count, b.frames = g.frames;
  b.texture = texture, b.rest_uv = rest_uv, b.faces = faces, b.vertices = vertices;
  return b;
}

/// The device kernels run on the host (HostBackend), host memory; as warp_texture_forward_cpu.
template <typename T>
void warp_texture_forward_emulated(const WarpGrid& g, const T* texture, const T* rest_uv, const int64_t* faces,
                                   const T* vertices, T* out, int32_t* ids);

/// As warp_texture_backward_cpu (grad_vertices / grad_texture overwritten; either may be null).
template <typename T>
void warp_texture_backward_emulated(const WarpGrid& g, const T* texture, const T* rest_uv, const int64_t* faces,
                                    const T* vertices, const int32_t* ids, const T* grad_out, T* grad_vertices,
                                    T* grad_texture);

#ifdef ANICLIPART_WITH_CUDA
/// On the GPU: every pointer in device memory of the current device; work queued on `stream` (a
/// cudaStream_t) and finished on return.
template <typename T>
void warp_texture_forward_cuda(const WarpGrid& g, const T* texture, const T* rest_uv, const int64_t* faces,
                               const T* vertices, T* out, int32_t* ids, void* stream);

/// Backward on the GPU: adds into grad_vertices / grad_texture (device memory, either null; the
/// caller zeroes them).
template <typename T>
void warp_texture_backward_cuda(const WarpGrid& g, const T* texture, const T* rest_uv, const int64_t* faces,
                                const T* vertices, const int32_t* ids, const T* grad_out, T* grad_vertices,
                                T* grad_texture, void* stream);
#endif

}  // namespace aniclipart::raster
