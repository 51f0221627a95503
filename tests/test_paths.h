// Paths the tests read: the source tree's test data, the shared fixtures, installed real clipart.
#pragma once

#include <cstdlib>
#include <string>

namespace aniclipart::test {

/// tests/data/<rel> in the source tree.
inline std::string data_path(const std::string& rel) { return std::string(ANICLIPART_SOURCE_DIR) + "/tests/data/" + rel; }

/// ../shared/<rel> beside the checkout (fixtures, peers).
inline std::string shared_path(const std::string& rel) { return std::string(ANICLIPART_SHARED_DIR) + "/" + rel; }

/// third_party/clipart/node_modules/<rel> (npm clipart installed by scripts/setup.sh).
inline std::string npm_clipart_path(const std::string& rel) {
  return std::string(ANICLIPART_SOURCE_DIR) + "/third_party/clipart/node_modules/" + rel;
}

/// Debian's openclipart-svg data directory.
inline std::string openclipart_path(const std::string& rel) { return "/usr/share/openclipart/svg/" + rel; }

/// A scratch directory for test outputs (created by CTest's working directory).
inline std::string temp_dir() {
  const char* t = std::getenv("TMPDIR");
  return t ? t : "/tmp";
}

}  // namespace aniclipart::test
