// A device_pipeline.h Backend whose "device" is host memory and whose launches are plain loops over
// the index range: the device kernels run as they would on a GPU, one index after another (so the
// atomics are plain adds and the results are deterministic). Used by the tests to check the device
// code path against the CPU kernels on machines without a GPU.
#pragma once

#include <cstdint>
#include <cstring>
#include <memory>
#include <vector>

namespace aniclipart::raster::device {

class HostBackend {
 public:
  /// n zeroed values of U, alive as long as the backend.
  template <typename U>
  U* alloc(size_t n) {
    blocks_.emplace_back(new unsigned char[n * sizeof(U)]());
    return reinterpret_cast<U*>(blocks_.back().get());
  }
  /// A copy of `v` in backend memory.
  template <typename U>
  const U* upload(const std::vector<U>& v) {
    U* d = alloc<U>(v.size() + 1);
    if (!v.empty()) std::memcpy(static_cast<void*>(d), v.data(), v.size() * sizeof(U));
    return d;
  }
  template <typename U>
  void download(U* host, const U* src, size_t n) {
    std::memcpy(static_cast<void*>(host), src, n * sizeof(U));
  }
  template <typename Kernel>
  void launch(int64_t n, const Kernel& k) {
    for (int64_t i = 0; i < n; ++i) k(i);
  }
  /// out[i] = Σ in[0..i); returns Σ in.
  int64_t exclusive_scan(const int64_t* in, int64_t* out, int64_t n) {
    int64_t s = 0;
    for (int64_t i = 0; i < n; ++i) {
      out[i] = s;
      s += in[i];
    }
    return s;
  }

 private:
  std::vector<std::unique_ptr<unsigned char[]>> blocks_;
};

}  // namespace aniclipart::raster::device
