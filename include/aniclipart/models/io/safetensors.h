// safetensors files: a validating, memory-mapped reader and an atomic writer.
//
// Format: 8-byte little-endian header length N, N bytes of JSON
//   {"__metadata__": {str: str}, "<name>": {"dtype": "F32", "shape": [..], "data_offsets": [begin, end]}, ...}
// then the raw little-endian C-order tensor data; offsets are relative to the first data byte.
#pragma once

#include <ATen/core/Tensor.h>

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace aniclipart::models {

/// One tensor entry of a safetensors header.
struct TensorInfo {
  std::string name;            ///< the key, e.g. "text_model.final_layer_norm.weight"
  std::string dtype_name;      ///< as written in the file: "F32", "F16", "BF16", "I64", ...
  at::ScalarType dtype;        ///< the matching LibTorch dtype
  std::vector<int64_t> shape;  ///< PyTorch order; empty for a 0-d tensor
  uint64_t begin = 0;          ///< first byte, relative to the data section
  uint64_t end = 0;            ///< one past the last byte
};

/// Safetensors dtype name → LibTorch dtype. Supported: F64 F32 F16 BF16 I64 I32 I16 I8 U8 BOOL.
/// Returns false for anything else (F8_*, U16, ...).
bool safetensors_dtype(const std::string& name, at::ScalarType* out);

/// LibTorch dtype → safetensors dtype name; throws Error(Usage) for an unsupported dtype.
std::string safetensors_dtype_name(at::ScalarType dtype);

/// A memory-mapped, fully validated safetensors file. Cheap to copy (shares the mapping).
/// Tensors returned by tensor() are zero-copy CPU views that keep the mapping alive.
class SafetensorsFile {
 public:
  /// Maps and validates `path`. Every problem of the header (length, JSON, unknown dtype, shape × dtype size
  /// ≠ byte range, offsets out of range, overlapping or non-contiguous ranges, trailing bytes) is collected
  /// and reported at once in one Error(BadInput) that names the file and each key.
  static SafetensorsFile open(const std::string& path);

  const std::string& path() const;
  /// Every tensor, sorted by name.
  const std::vector<TensorInfo>& tensors() const;
  /// The entry for `name`, or nullptr.
  const TensorInfo* find(const std::string& name) const;
  /// `__metadata__` (string → string); empty when absent.
  const std::map<std::string, std::string>& metadata() const;

  /// The tensor `name` as a CPU tensor of its file dtype and shape, viewing the mapping (copy-on-write:
  /// writing to it never touches the file). Throws Error(BadInput) naming the file when `name` is absent.
  at::Tensor tensor(const std::string& name) const;

 private:
  struct Impl;
  std::shared_ptr<const Impl> impl_;
};

/// Serialises named tensors as safetensors bytes (tensors made contiguous and moved to the CPU; entries in
/// sorted-name order; header padded with spaces to a multiple of 8).
std::string safetensors_serialize(const std::vector<std::pair<std::string, at::Tensor>>& tensors,
                                  const std::map<std::string, std::string>& metadata = {});

/// Writes named tensors to `path` atomically (core::write_file_atomic). Duplicate names → Error(Usage).
void safetensors_write(const std::string& path, const std::vector<std::pair<std::string, at::Tensor>>& tensors,
                       const std::map<std::string, std::string>& metadata = {});

/// Loads every tensor of a safetensors file as owned CPU tensors in their file dtype.
std::map<std::string, at::Tensor> safetensors_load_all(const std::string& path);

/// Shape as the manifests print it: "320x4x3x3", "scalar" for 0-d.
std::string shape_string(const std::vector<int64_t>& shape);

}  // namespace aniclipart::models
