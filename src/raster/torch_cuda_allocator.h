// Device memory for the CUDA backends from LibTorch's caching allocator (CUDA builds only), so the
// kernels' scratch shows in LibTorch's memory statistics and is reused between calls.
#pragma once

#include <c10/cuda/CUDACachingAllocator.h>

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

}  // namespace aniclipart::raster::device
