// Test helper: reads arrays from a NumPy .npz (a zip of .npy files, stored or deflated) into
// tensors, so the peers' reference data can be used without Python.
#pragma once

#include <ATen/ATen.h>
#include <zlib.h>

#include "npy.h"

#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace aniclipart::test {

// All arrays of an .npz, keyed by name without ".npy".
inline std::map<std::string, at::Tensor> read_npz(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open");
  const std::string zip((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto* u = reinterpret_cast<const unsigned char*>(zip.data());
  std::map<std::string, at::Tensor> out;
  size_t pos = 0;
  while (pos + 30 <= zip.size() && le32(u + pos) == 0x04034b50) {
    const uint16_t method = le16(u + pos + 8);
    const uint32_t csize = le32(u + pos + 18), usize = le32(u + pos + 22);
    const uint16_t nlen = le16(u + pos + 26), xlen = le16(u + pos + 28);
    if (le16(u + pos + 6) & 8) throw std::runtime_error(path + ": zip data descriptors not supported");
    std::string name = zip.substr(pos + 30, nlen);
    const size_t data = pos + 30 + nlen + xlen;
    std::string raw;
    if (method == 0) {
      raw = zip.substr(data, csize);
    } else if (method == 8) {
      raw.resize(usize);
      z_stream zs{};
      inflateInit2(&zs, -15);
      zs.next_in = const_cast<Bytef*>(u + data);
      zs.avail_in = csize;
      zs.next_out = reinterpret_cast<Bytef*>(raw.data());
      zs.avail_out = usize;
      const int rc = inflate(&zs, Z_FINISH);
      inflateEnd(&zs);
      if (rc != Z_STREAM_END) throw std::runtime_error(path + ": inflate failed for " + name);
    } else {
      throw std::runtime_error(path + ": unsupported zip method");
    }
    if (name.size() > 4 && name.substr(name.size() - 4) == ".npy") name.resize(name.size() - 4);
    out[name] = parse_npy(raw, name);
    pos = data + csize;
  }
  return out;
}

}  // namespace aniclipart::test
