// Helpers for the tests that run the importer over real clipart corpora.
#pragma once

#include <algorithm>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace aniclipart::svg::test {

/// Every *.svg under `dir`, sorted; empty when `dir` does not exist.
inline std::vector<std::string> svg_files_under(const std::string& dir) {
  std::vector<std::string> out;
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) return out;
  for (auto it = std::filesystem::recursive_directory_iterator(dir, ec);
       it != std::filesystem::recursive_directory_iterator(); it.increment(ec)) {
    if (ec) break;
    if (it->is_regular_file(ec) && it->path().extension() == ".svg") out.push_back(it->path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

/// Every `step`-th element of `files`, starting with the first.
inline std::vector<std::string> every_nth(const std::vector<std::string>& files, size_t step) {
  std::vector<std::string> out;
  for (size_t i = 0; i < files.size(); i += step) out.push_back(files[i]);
  return out;
}

/// The part of an error message after "<file>: " with numbers and quoted text masked, so that
/// messages can be counted by kind.
inline std::string error_kind(const std::string& file, const std::string& what) {
  std::string s = what.compare(0, file.size() + 2, file + ": ") == 0 ? what.substr(file.size() + 2) : what;
  if (s.compare(0, 5, "line ") == 0) {
    const size_t c = s.find(": ");
    if (c != std::string::npos) s = s.substr(c + 2);
  }
  std::string o;
  bool in_quote = false;
  for (char ch : s) {
    if (ch == '"') {
      in_quote = !in_quote;
      if (in_quote) o += "\"…\"";
      continue;
    }
    if (in_quote) continue;
    if (ch >= '0' && ch <= '9') {
      if (o.empty() || o.back() != '#') o += '#';
      continue;
    }
    o += ch;
  }
  return o;
}

}  // namespace aniclipart::svg::test
