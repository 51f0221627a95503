// Entry points of the batched device rasterizer (device_kernels.h, device_pipeline.h): all frames in
// one go, geometry on the host, per-edge / per-row / per-pixel kernels on the backend.
#pragma once

#include <cstddef>
#include <cstdint>

#include "aniclipart/raster/rasterize.h"
#include "device_kernels.h"

namespace aniclipart::raster {

/// The device kernels run on the host (HostBackend), all pointers host memory. points [F, N, 2],
/// colors [L, 4], out [F, H, W, 4] premultiplied. Equals rasterize_forward_cpu frame by frame.
template <typename T>
void rasterize_forward_emulated(const RasterLayout& layout, const T* points, int64_t frames, const T* colors, T* out);

/// Backward of rasterize_forward_emulated: adds ∂L/∂points into grad_points [F, N, 2] and
/// ∂L/∂colors per frame into grad_colors [F, L, 4] (the caller zeroes both). The frames are split
/// into runs whose pixel tapes fit `tape_budget` bytes (the CUDA backward's rule; default 2 GiB).
template <typename T>
void rasterize_backward_emulated(const RasterLayout& layout, const T* points, int64_t frames, const T* colors,
                                 const T* grad_out, T* grad_points, T* grad_colors,
                                 size_t tape_budget = device::kDefaultTapeBudget);

#ifdef ANICLIPART_WITH_CUDA
/// On the GPU: points_host [F, N, 2] in host memory; colors [L, 4], out [F, H, W, 4] in device
/// memory of the current device; work is queued on `stream` (a cudaStream_t) and finished on return.
template <typename T>
void rasterize_forward_cuda(const RasterLayout& layout, const T* points_host, int64_t frames, const T* colors, T* out,
                            void* stream);

/// Backward on the GPU: grad_out and grad_colors [F, L, 4] in device memory, grad_points_host
/// [F, N, 2] in host memory (both accumulate; the caller zeroes them). Frames are processed in runs
/// whose pixel tapes fit in 2 GiB of device memory.
template <typename T>
void rasterize_backward_cuda(const RasterLayout& layout, const T* points_host, int64_t frames, const T* colors,
                             const T* grad_out, T* grad_points_host, T* grad_colors, void* stream);
#endif

}  // namespace aniclipart::raster
