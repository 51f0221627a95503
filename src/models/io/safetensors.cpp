// Memory-mapped safetensors reader with full header validation, and the writer.
#include "aniclipart/models/io/safetensors.h"

#include <ATen/ATen.h>
#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <nlohmann/json.hpp>
#include <set>

#include "aniclipart/core/atomic_file.h"
#include "aniclipart/core/error.h"

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "safetensors data is little-endian; add byte swapping");

namespace aniclipart::models {
namespace {

// Headers larger than this are refused (the real UNet header is ~150 kB; safetensors itself caps at 100 MB).
constexpr uint64_t kMaxHeaderBytes = 100ull << 20;

struct DTypeRow {
  const char* name;
  at::ScalarType type;
};
const DTypeRow kDTypes[] = {
    {"F64", at::kDouble}, {"F32", at::kFloat}, {"F16", at::kHalf}, {"BF16", at::kBFloat16}, {"I64", at::kLong},
    {"I32", at::kInt},    {"I16", at::kShort}, {"I8", at::kChar},  {"U8", at::kByte},        {"BOOL", at::kBool},
};

std::string shape_text(const std::vector<int64_t>& shape) {
  std::string s = "[";
  for (size_t i = 0; i < shape.size(); ++i) s += (i ? ", " : "") + std::to_string(shape[i]);
  return s + "]";
}

// Owns the mapping; unmapped when the last file handle or tensor view is gone.
struct Mapping {
  void* addr = nullptr;
  size_t size = 0;
  ~Mapping() {
    if (addr && size) munmap(addr, size);
  }
};

}  // namespace

struct SafetensorsFile::Impl {
  std::string path;
  std::shared_ptr<Mapping> mapping;
  const uint8_t* data = nullptr;  // first byte of the data section
  uint64_t data_size = 0;
  std::vector<TensorInfo> tensors;
  std::map<std::string, std::string> metadata;
};

bool safetensors_dtype(const std::string& name, at::ScalarType* out) {
  for (const auto& row : kDTypes)
    if (name == row.name) {
      *out = row.type;
      return true;
    }
  return false;
}

std::string safetensors_dtype_name(at::ScalarType dtype) {
  for (const auto& row : kDTypes)
    if (row.type == dtype) return row.name;
  throw usage_error(str_cat("safetensors: unsupported dtype ", c10::toString(dtype)));
}

std::string shape_string(const std::vector<int64_t>& shape) {
  if (shape.empty()) return "scalar";
  std::string s;
  for (size_t i = 0; i < shape.size(); ++i) s += (i ? "x" : "") + std::to_string(shape[i]);
  return s;
}

SafetensorsFile SafetensorsFile::open(const std::string& path) {
  auto impl = std::make_shared<Impl>();
  impl->path = path;
  int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw input_error(path, str_cat("cannot open: ", std::strerror(errno)));
  struct stat st {};
  if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    throw input_error(path, "not a regular file");
  }
  const uint64_t file_size = static_cast<uint64_t>(st.st_size);
  if (file_size < 8) {
    ::close(fd);
    throw input_error(path, str_cat("truncated safetensors file: ", file_size, " bytes, less than the 8-byte header length"));
  }
  auto mapping = std::make_shared<Mapping>();
  // MAP_PRIVATE + PROT_WRITE: tensors may be written to (copy-on-write) without touching the file.
  void* addr = mmap(nullptr, file_size, PROT_READ | PROT_WRITE, MAP_PRIVATE, fd, 0);
  ::close(fd);
  if (addr == MAP_FAILED) throw input_error(path, str_cat("cannot map: ", std::strerror(errno)));
  mapping->addr = addr;
  mapping->size = file_size;
  impl->mapping = mapping;
  const auto* bytes = static_cast<const uint8_t*>(addr);

  uint64_t header_len = 0;
  for (int i = 7; i >= 0; --i) header_len = (header_len << 8) | bytes[i];
  if (header_len < 2 || header_len > kMaxHeaderBytes || header_len > file_size - 8)
    throw input_error(path, str_cat("bad safetensors header length ", header_len, " (file has ", file_size,
                                    " bytes; the header must fit and be at most ", kMaxHeaderBytes, " bytes)",
                                    header_len > file_size - 8 ? ": the file is truncated or not safetensors" : ""));
  nlohmann::json header;
  try {
    header = nlohmann::json::parse(bytes + 8, bytes + 8 + header_len);
  } catch (const std::exception& e) {
    throw input_error(path, str_cat("safetensors header is not valid JSON: ", e.what()));
  }
  if (!header.is_object()) throw input_error(path, "safetensors header is not a JSON object");
  impl->data = bytes + 8 + header_len;
  impl->data_size = file_size - 8 - header_len;

  std::vector<std::string> problems;
  for (auto it = header.begin(); it != header.end(); ++it) {
    const std::string& key = it.key();
    const nlohmann::json& v = it.value();
    if (key == "__metadata__") {
      if (!v.is_object()) {
        problems.push_back("__metadata__ is not an object");
        continue;
      }
      for (auto m = v.begin(); m != v.end(); ++m) {
        if (m.value().is_string())
          impl->metadata[m.key()] = m.value().get<std::string>();
        else
          problems.push_back(str_cat("__metadata__[\"", m.key(), "\"] is not a string"));
      }
      continue;
    }
    const std::string where = "tensor '" + key + "'";
    if (!v.is_object() || !v.contains("dtype") || !v.contains("shape") || !v.contains("data_offsets")) {
      problems.push_back(where + ": entry must be an object with dtype, shape and data_offsets");
      continue;
    }
    TensorInfo info;
    info.name = key;
    bool ok = true;
    if (!v["dtype"].is_string()) {
      problems.push_back(where + ": dtype is not a string");
      ok = false;
    } else {
      info.dtype_name = v["dtype"].get<std::string>();
      if (!safetensors_dtype(info.dtype_name, &info.dtype)) {
        problems.push_back(where + ": unsupported dtype \"" + info.dtype_name +
                           "\" (supported: F64 F32 F16 BF16 I64 I32 I16 I8 U8 BOOL)");
        ok = false;
      }
    }
    uint64_t numel = 1;
    if (!v["shape"].is_array()) {
      problems.push_back(where + ": shape is not an array");
      ok = false;
    } else {
      for (const auto& d : v["shape"]) {
        if (!d.is_number_integer() || d.get<int64_t>() < 0) {
          problems.push_back(where + ": shape has a non-integer or negative dimension");
          ok = false;
          break;
        }
        const auto dim = d.get<int64_t>();
        info.shape.push_back(dim);
        if (__builtin_mul_overflow(numel, static_cast<uint64_t>(dim), &numel)) {
          problems.push_back(where + ": shape overflows");
          ok = false;
          break;
        }
      }
    }
    const auto& off = v["data_offsets"];
    if (!off.is_array() || off.size() != 2 || !off[0].is_number_unsigned() || !off[1].is_number_unsigned()) {
      problems.push_back(where + ": data_offsets must be two non-negative integers");
      ok = false;
    } else {
      info.begin = off[0].get<uint64_t>();
      info.end = off[1].get<uint64_t>();
      if (info.end < info.begin) {
        problems.push_back(str_cat(where, ": data_offsets [", info.begin, ", ", info.end, "] end before begin"));
        ok = false;
      } else if (info.end > impl->data_size) {
        problems.push_back(str_cat(where, ": data_offsets [", info.begin, ", ", info.end, "] beyond the data section of ",
                                   impl->data_size, " bytes (file truncated?)"));
        ok = false;
      }
    }
    if (ok) {
      const uint64_t elem = at::elementSize(info.dtype);
      uint64_t expected = 0;
      if (__builtin_mul_overflow(numel, elem, &expected) || expected != info.end - info.begin) {
        problems.push_back(str_cat(where, ": shape ", shape_text(info.shape), " × ", info.dtype_name, " needs ",
                                   numel * elem, " bytes but data_offsets give ", info.end - info.begin));
        ok = false;
      }
    }
    if (ok) impl->tensors.push_back(std::move(info));
  }
  // The data section must be covered exactly: ranges contiguous from 0, no overlap, no trailing bytes.
  if (problems.empty()) {
    std::vector<const TensorInfo*> by_offset;
    for (const auto& t : impl->tensors) by_offset.push_back(&t);
    std::sort(by_offset.begin(), by_offset.end(), [](const TensorInfo* a, const TensorInfo* b) {
      return a->begin != b->begin ? a->begin < b->begin : a->end < b->end;
    });
    uint64_t cursor = 0;
    const TensorInfo* prev = nullptr;
    for (const TensorInfo* t : by_offset) {
      if (t->begin < cursor)
        problems.push_back(str_cat("tensor '", t->name, "': data_offsets [", t->begin, ", ", t->end, "] overlap tensor '",
                                   prev->name, "' [", prev->begin, ", ", prev->end, "]"));
      else if (t->begin > cursor)
        problems.push_back(str_cat("tensor '", t->name, "': data_offsets begin at ", t->begin, " leaving a gap after byte ",
                                   cursor, prev ? " (end of tensor '" + prev->name + "')" : std::string()));
      cursor = std::max(cursor, t->end);
      prev = t;
    }
    if (cursor != impl->data_size)
      problems.push_back(str_cat("data section has ", impl->data_size, " bytes but the tensors cover ", cursor));
  }
  if (!problems.empty()) {
    std::string msg = str_cat("invalid safetensors file (", problems.size(), " problem", problems.size() > 1 ? "s" : "", "):");
    for (const auto& p : problems) msg += "\n  " + p;
    throw input_error(path, msg);
  }
  std::sort(impl->tensors.begin(), impl->tensors.end(),
            [](const TensorInfo& a, const TensorInfo& b) { return a.name < b.name; });
  SafetensorsFile f;
  f.impl_ = impl;
  return f;
}

const std::string& SafetensorsFile::path() const { return impl_->path; }
const std::vector<TensorInfo>& SafetensorsFile::tensors() const { return impl_->tensors; }
const std::map<std::string, std::string>& SafetensorsFile::metadata() const { return impl_->metadata; }

const TensorInfo* SafetensorsFile::find(const std::string& name) const {
  const auto& v = impl_->tensors;
  auto it = std::lower_bound(v.begin(), v.end(), name, [](const TensorInfo& t, const std::string& n) { return t.name < n; });
  return it != v.end() && it->name == name ? &*it : nullptr;
}

at::Tensor SafetensorsFile::tensor(const std::string& name) const {
  const TensorInfo* info = find(name);
  if (!info) throw input_error(impl_->path, "no tensor named '" + name + "'");
  auto opts = at::TensorOptions().dtype(info->dtype).device(at::kCPU);
  if (info->end == info->begin) return at::empty(info->shape, opts);
  auto* ptr = const_cast<uint8_t*>(impl_->data + info->begin);
  const size_t elem = at::elementSize(info->dtype);
  if (reinterpret_cast<uintptr_t>(ptr) % elem != 0) {
    // Misaligned data (legal in the format, never written by the reference tools): copy into aligned memory.
    at::Tensor t = at::empty(info->shape, opts);
    std::memcpy(t.data_ptr(), ptr, info->end - info->begin);
    return t;
  }
  std::shared_ptr<Mapping> keep = impl_->mapping;
  return at::from_blob(ptr, info->shape, [keep](void*) mutable { keep.reset(); }, opts);
}

std::string safetensors_serialize(const std::vector<std::pair<std::string, at::Tensor>>& tensors,
                                  const std::map<std::string, std::string>& metadata) {
  std::vector<std::pair<std::string, at::Tensor>> sorted;
  std::set<std::string> seen;
  for (const auto& [name, t] : tensors) {
    if (name == "__metadata__") throw usage_error("safetensors: '__metadata__' is not a valid tensor name");
    if (!seen.insert(name).second) throw usage_error("safetensors: duplicate tensor name '" + name + "'");
    if (!t.defined()) throw usage_error("safetensors: tensor '" + name + "' is undefined");
    sorted.emplace_back(name, t.detach().to(at::kCPU).contiguous());
  }
  std::sort(sorted.begin(), sorted.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  nlohmann::json header = nlohmann::json::object();
  if (!metadata.empty()) header["__metadata__"] = metadata;
  uint64_t offset = 0;
  for (const auto& [name, t] : sorted) {
    const uint64_t n = t.numel() * t.element_size();
    header[name] = {{"dtype", safetensors_dtype_name(t.scalar_type())},
                    {"shape", std::vector<int64_t>(t.sizes().begin(), t.sizes().end())},
                    {"data_offsets", {offset, offset + n}}};
    offset += n;
  }
  std::string json = header.dump();
  json.append((8 - json.size() % 8) % 8, ' ');
  std::string out;
  out.reserve(8 + json.size() + offset);
  uint64_t len = json.size();
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<char>((len >> (8 * i)) & 0xff));
  out += json;
  for (const auto& [name, t] : sorted)
    out.append(static_cast<const char*>(t.data_ptr()), static_cast<size_t>(t.numel() * t.element_size()));
  return out;
}

void safetensors_write(const std::string& path, const std::vector<std::pair<std::string, at::Tensor>>& tensors,
                       const std::map<std::string, std::string>& metadata) {
  core::write_file_atomic(path, safetensors_serialize(tensors, metadata));
}

std::map<std::string, at::Tensor> safetensors_load_all(const std::string& path) {
  SafetensorsFile f = SafetensorsFile::open(path);
  std::map<std::string, at::Tensor> out;
  for (const auto& t : f.tensors()) out[t.name] = f.tensor(t.name).clone();
  return out;
}

}  // namespace aniclipart::models
