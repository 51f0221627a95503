// What the CUDA paths take from LibTorch (CUDA builds only): device memory from its caching allocator,
// so the kernels' scratch shows in LibTorch's memory statistics and is reused between calls, and the
// stream its ops on a tensor's device are queued on.
#pragma once

#include <ATen/core/Tensor.h>
#include <c10/cuda/CUDACachingAllocator.h>
#include <c10/cuda/CUDAStream.h>

#include "cuda_backend.h"

namespace aniclipart::raster::device {

inline DeviceAllocator torch_cuda_allocator() {
  DeviceAllocator a;
  a.alloc = [](size_t bytes, void* stream) {
    return c10::cuda::CUDACachingAllocator::raw_alloc_with_stream(bytes, static_cast<cudaStream_t>(stream));
  };
  a.release = [](void* p) { c10::cuda::CUDACachingAllocator::raw_delete(p); };
  return a;
}

/// LibTorch's current stream on `t`'s CUDA device, as the cudaStream_t the backends take.
inline void* current_cuda_stream(const at::Tensor& t) {
  return c10::cuda::getCurrentCUDAStream(t.device().index()).stream();
}

}  // namespace aniclipart::raster::device
