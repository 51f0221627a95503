// Test helper: reads a NumPy .npy buffer or file into a tensor (no zlib needed).
#pragma once

#include <ATen/ATen.h>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

namespace aniclipart::test {

inline uint32_t le32(const unsigned char* p) { return p[0] | (p[1] << 8) | (p[2] << 16) | (uint32_t(p[3]) << 24); }
inline uint16_t le16(const unsigned char* p) { return uint16_t(p[0] | (p[1] << 8)); }

// Parses one .npy buffer (little-endian <f4, <f8, <i4, <i8, C order).
inline at::Tensor parse_npy(const std::string& buf, const std::string& name) {
  if (buf.size() < 10 || buf.compare(1, 5, "NUMPY") != 0) throw std::runtime_error(name + ": not an .npy");
  const auto* u = reinterpret_cast<const unsigned char*>(buf.data());
  const int major = u[6];
  size_t hlen = major == 1 ? le16(u + 8) : le32(u + 8);
  size_t hstart = major == 1 ? 10 : 12;
  const std::string header = buf.substr(hstart, hlen);
  auto field = [&](const std::string& key) {
    size_t p = header.find("'" + key + "'");
    if (p == std::string::npos) throw std::runtime_error(name + ": no " + key);
    return header.substr(header.find(':', p) + 1);
  };
  std::string descr = field("descr");
  descr = descr.substr(descr.find('\'') + 1, 3);
  if (field("fortran_order").find("True") < field("fortran_order").find(',')) throw std::runtime_error(name + ": fortran order");
  std::string shape_text = field("shape");
  shape_text = shape_text.substr(shape_text.find('(') + 1, shape_text.find(')') - shape_text.find('(') - 1);
  std::vector<int64_t> shape;
  for (size_t p = 0; p < shape_text.size();) {
    size_t q = shape_text.find(',', p);
    std::string tok = shape_text.substr(p, q == std::string::npos ? std::string::npos : q - p);
    if (tok.find_first_of("0123456789") != std::string::npos) shape.push_back(std::stoll(tok));
    if (q == std::string::npos) break;
    p = q + 1;
  }
  at::ScalarType st;
  if (descr == "<f4") st = at::kFloat;
  else if (descr == "<f8") st = at::kDouble;
  else if (descr == "<i4") st = at::kInt;
  else if (descr == "<i8") st = at::kLong;
  else throw std::runtime_error(name + ": unsupported dtype " + descr);
  at::Tensor t = at::empty(shape, st);
  const size_t bytes = t.numel() * t.element_size();
  if (hstart + hlen + bytes > buf.size()) throw std::runtime_error(name + ": truncated");
  std::memcpy(t.data_ptr(), buf.data() + hstart + hlen, bytes);
  return t;
}

inline at::Tensor read_npy(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open");
  return parse_npy(std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>()), path);
}

}  // namespace aniclipart::test
