// CudaBackend: the device kernels (device_kernels.h, warp_device_kernels.h) on a CUDA GPU. No LibTorch here:
// memory comes from the allocator the caller passes (rasterize_cuda.cpp hands in LibTorch's).
#include <cuda_runtime.h>

#include <cub/device/device_scan.cuh>

#include <string>

#include "aniclipart/core/error.h"
#include "cuda_backend.h"
#include "device_kernels.h"
#include "warp_device_kernels.h"

namespace aniclipart::raster::device {
namespace {

void check(cudaError_t e, const char* what) {
  if (e != cudaSuccess)
    throw Error(ErrorKind::Internal, std::string("CUDA rasterizer: ") + what + ": " + cudaGetErrorString(e));
}

cudaStream_t as_stream(void* s) { return static_cast<cudaStream_t>(s); }

template <typename Kernel>
__global__ void for_each_index(int64_t n, Kernel k) {
  const int64_t i = static_cast<int64_t>(blockIdx.x) * blockDim.x + threadIdx.x;
  if (i < n) k(i);
}

constexpr int kThreads = 256;

}  // namespace

CudaBackend::~CudaBackend() {
  cudaStreamSynchronize(as_stream(stream_));  // no throwing from a destructor
  for (void* p : blocks_) allocator_.release(p);
}

void* CudaBackend::alloc_zeroed(size_t bytes) {
  if (bytes == 0) bytes = 1;
  void* p = allocator_.alloc(bytes, stream_);
  if (!p) throw Error(ErrorKind::Internal, "CUDA rasterizer: out of device memory (" + std::to_string(bytes) + " bytes)");
  blocks_.push_back(p);
  check(cudaMemsetAsync(p, 0, bytes, as_stream(stream_)), "cudaMemsetAsync");
  return p;
}

void CudaBackend::copy_to_device(void* dst, const void* src, size_t bytes) {
  check(cudaMemcpyAsync(dst, src, bytes, cudaMemcpyHostToDevice, as_stream(stream_)), "cudaMemcpyAsync H2D");
  check(cudaStreamSynchronize(as_stream(stream_)), "cudaStreamSynchronize");
}

void CudaBackend::copy_to_host(void* dst, const void* src, size_t bytes) {
  check(cudaMemcpyAsync(dst, src, bytes, cudaMemcpyDeviceToHost, as_stream(stream_)), "cudaMemcpyAsync D2H");
  check(cudaStreamSynchronize(as_stream(stream_)), "cudaStreamSynchronize");
}

template <typename Kernel>
void CudaBackend::launch(int64_t n, const Kernel& k) {
  if (n <= 0) return;
  const int64_t blocks = (n + kThreads - 1) / kThreads;
  if (blocks > 0x7fffffff) throw Error(ErrorKind::Internal, "CUDA rasterizer: launch too large");
  for_each_index<Kernel><<<static_cast<unsigned>(blocks), kThreads, 0, as_stream(stream_)>>>(n, k);
  check(cudaGetLastError(), "kernel launch");
}

int64_t CudaBackend::exclusive_scan(const int64_t* in, int64_t* out, int64_t n) {
  if (n <= 0) return 0;
  if (n > 0x7fffffff) throw Error(ErrorKind::Internal, "CUDA rasterizer: scan too large");
  size_t temp = 0;
  check(cub::DeviceScan::ExclusiveSum(nullptr, temp, in, out, static_cast<int>(n), as_stream(stream_)),
        "cub scan (size)");
  void* scratch = alloc_zeroed(temp);
  check(cub::DeviceScan::ExclusiveSum(scratch, temp, in, out, static_cast<int>(n), as_stream(stream_)), "cub scan");
  int64_t last[2] = {0, 0};
  copy_to_host(&last[0], in + n - 1, sizeof(int64_t));
  copy_to_host(&last[1], out + n - 1, sizeof(int64_t));
  return last[0] + last[1];
}

#define ANICLIPART_CUDA_KERNELS(T)                                                          \
  template void CudaBackend::launch<AccumulateEdges<T>>(int64_t, const AccumulateEdges<T>&); \
  template void CudaBackend::launch<PrefixRows<T>>(int64_t, const PrefixRows<T>&);           \
  template void CudaBackend::launch<CompositePixels<T>>(int64_t, const CompositePixels<T>&); \
  template void CudaBackend::launch<CountTape<T>>(int64_t, const CountTape<T>&);             \
  template void CudaBackend::launch<BackwardPixels<T>>(int64_t, const BackwardPixels<T>&);   \
  template void CudaBackend::launch<EdgeGradients<T>>(int64_t, const EdgeGradients<T>&);            \
  template void CudaBackend::launch<WarpCoverTriangles<T>>(int64_t, const WarpCoverTriangles<T>&);  \
  template void CudaBackend::launch<WarpShadePixels<T>>(int64_t, const WarpShadePixels<T>&);        \
  template void CudaBackend::launch<WarpBackwardPixels<T>>(int64_t, const WarpBackwardPixels<T>&);
ANICLIPART_CUDA_KERNELS(float)
ANICLIPART_CUDA_KERNELS(double)
#undef ANICLIPART_CUDA_KERNELS
template void CudaBackend::launch<WarpFillIds>(int64_t, const WarpFillIds&);

}  // namespace aniclipart::raster::device
