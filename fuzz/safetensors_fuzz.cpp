// libFuzzer target: arbitrary bytes as a safetensors file must give a valid file or one aniclipart::Error,
// never a crash, hang or out-of-bounds read.
#include <ATen/ATen.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <string>

#include "aniclipart/core/error.h"
#include "aniclipart/models/io/safetensors.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string path = "/tmp/aniclipart_safetensors_fuzz_" + std::to_string(getpid()) + ".safetensors";
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return 0;
  std::fwrite(data, 1, size, f);
  std::fclose(f);
  try {
    auto file = aniclipart::models::SafetensorsFile::open(path);
    for (const auto& t : file.tensors()) {
      at::Tensor x = file.tensor(t.name);
      if (x.numel() > 0) (void)x.sum().item<double>();  // touch every byte of every tensor
    }
  } catch (const aniclipart::Error&) {
  }
  return 0;
}
