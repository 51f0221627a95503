// Deterministic samples of real clipart for the corpus test and the benchmark.
#pragma once

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "test_paths.h"

namespace aniclipart::test {

/// Every `.svg` under `dir` (recursively), sorted, then `count` of them at an even stride
/// (all of them when there are fewer). Empty when the folder is missing.
inline std::vector<std::string> sorted_sample(const std::string& dir, size_t count) {
  std::vector<std::string> all;
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) return all;
  for (auto it = std::filesystem::recursive_directory_iterator(dir, ec); it != std::filesystem::recursive_directory_iterator();
       it.increment(ec)) {
    if (ec) break;
    if (it->is_regular_file() && it->path().extension() == ".svg") all.push_back(it->path().string());
  }
  std::sort(all.begin(), all.end());
  if (all.size() <= count) return all;
  std::vector<std::string> out;
  for (size_t i = 0; i < count; ++i) out.push_back(all[i * all.size() / count]);
  return out;
}

/// The openclipart people + animals sample (half each side of the count from each folder).
inline std::vector<std::string> openclipart_sample(size_t count) {
  std::vector<std::string> a = sorted_sample(openclipart_path("people"), count / 2);
  const std::vector<std::string> b = sorted_sample(openclipart_path("animals"), count - count / 2);
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

inline std::vector<std::string> twemoji_sample(size_t count) { return sorted_sample(npm_clipart_path("@twemoji/svg"), count); }

}  // namespace aniclipart::test
