// Comparison helpers for the model parity tests: relative L2 / max-abs against float64 references,
// and manifest (TSV) key/shape comparison.
#pragma once

#include <ATen/ATen.h>

#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "aniclipart/models/io/safetensors.h"

namespace aniclipart::test {

/// ‖a − b‖₂ / ‖b‖₂ computed in float64 on the CPU.
inline double rel_l2(const at::Tensor& a, const at::Tensor& b) {
  const at::Tensor a64 = a.detach().to(at::kCPU, at::kDouble), b64 = b.detach().to(at::kCPU, at::kDouble);
  return (a64 - b64).norm().item<double>() / b64.norm().item<double>();
}

/// max |a − b| in float64.
inline double max_abs(const at::Tensor& a, const at::Tensor& b) {
  const at::Tensor a64 = a.detach().to(at::kCPU, at::kDouble), b64 = b.detach().to(at::kCPU, at::kDouble);
  return (a64 - b64).abs().max().item<double>();
}

/// Reads a manifest TSV (header `key shape dtype numel`) as ordered (key, shape) pairs.
/// A manifest TSV's key and shape columns as "key\tshape\n" lines, in the file's order (the first
/// line is the header) — what `aniclipart dev keys` prints.
inline std::string manifest_key_shape_lines(const std::string& path) {
  std::ifstream in(path);
  std::string line, out;
  std::getline(in, line);
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::string key, shape;
    std::getline(ls, key, '\t');
    std::getline(ls, shape, '\t');
    out += key + "\t" + shape + "\n";
  }
  return out;
}

inline std::vector<std::pair<std::string, std::vector<int64_t>>> read_manifest_tsv(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::pair<std::string, std::vector<int64_t>>> rows;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::istringstream ls(line);
    std::string key, shape;
    std::getline(ls, key, '\t');
    std::getline(ls, shape, '\t');
    std::vector<int64_t> dims;
    if (shape != "scalar") {
      std::istringstream ss(shape);
      std::string d;
      while (std::getline(ss, d, 'x')) dims.push_back(std::stoll(d));
    }
    rows.emplace_back(key, dims);
  }
  return rows;
}

/// "" when `got` and `want` hold the same keys with the same shapes; otherwise one line per missing,
/// unexpected or mis-shaped key.
inline std::string compare_keys(const std::vector<std::pair<std::string, std::vector<int64_t>>>& got,
                                const std::vector<std::pair<std::string, std::vector<int64_t>>>& want) {
  std::map<std::string, std::vector<int64_t>> g(got.begin(), got.end()), w(want.begin(), want.end());
  std::ostringstream os;
  for (const auto& [k, s] : w) {
    auto it = g.find(k);
    if (it == g.end()) os << "missing " << k << "\n";
    else if (it->second != s)
      os << "mis-shaped " << k << ": " << models::shape_string(it->second) << " vs " << models::shape_string(s) << "\n";
  }
  for (const auto& [k, s] : g)
    if (!w.count(k)) os << "unexpected " << k << "\n";
  if (got.size() != g.size()) os << "duplicate keys in the module\n";
  return os.str();
}

}  // namespace aniclipart::test
