// A device_pipeline.h Backend on a CUDA GPU: memory from a caller-supplied allocator (LibTorch's
// caching allocator in rasterize_cuda.cpp), copies and launches queued on one stream. The launch and
// scan are defined in cuda_backend.cu (compiled by nvcc); this header needs no CUDA headers.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace aniclipart::raster::device {

/// Device memory for the backend: alloc(bytes, stream) and release(ptr).
struct DeviceAllocator {
  void* (*alloc)(size_t bytes, void* stream) = nullptr;
  void (*release)(void* ptr) = nullptr;
};

class CudaBackend {
 public:
  /// `stream` is a cudaStream_t (nullptr: the legacy default stream).
  CudaBackend(void* stream, DeviceAllocator allocator) : stream_(stream), allocator_(allocator) {}
  /// Waits for the queued work, then returns the memory.
  ~CudaBackend();
  CudaBackend(const CudaBackend&) = delete;
  CudaBackend& operator=(const CudaBackend&) = delete;

  /// n zeroed values of U in device memory, alive as long as the backend.
  template <typename U>
  U* alloc(size_t n) {
    return static_cast<U*>(alloc_zeroed(n * sizeof(U)));
  }
  /// A device copy of `v` (the copy is finished on return: `v` may go away).
  template <typename U>
  const U* upload(const std::vector<U>& v) {
    U* d = alloc<U>(v.size() + 1);
    if (!v.empty()) copy_to_device(d, v.data(), v.size() * sizeof(U));
    return d;
  }
  /// Copies n values from device memory into host memory (waits for the queued work first).
  template <typename U>
  void download(U* host, const U* src, size_t n) {
    copy_to_host(host, src, n * sizeof(U));
  }
  /// Runs k(i) for i in [0, n), one GPU thread per index. Defined in cuda_backend.cu for the
  /// kernels of device_kernels.h.
  template <typename Kernel>
  void launch(int64_t n, const Kernel& k);
  /// out[i] = Σ in[0..i) on the device; returns Σ in.
  int64_t exclusive_scan(const int64_t* in, int64_t* out, int64_t n);

 private:
  void* alloc_zeroed(size_t bytes);
  void copy_to_device(void* dst, const void* src, size_t bytes);
  void copy_to_host(void* dst, const void* src, size_t bytes);

  void* stream_;
  DeviceAllocator allocator_;
  std::vector<void*> blocks_;
};

}  // namespace aniclipart::raster::device
