// Collects "unsupported feature" diagnostics: one line per kind, with an occurrence count.
#pragma once

#include <map>
#include <string>
#include <vector>

namespace aniclipart::svg::detail {

class Warnings {
 public:
  /// Records one occurrence of `kind` (e.g. "<text> element (not rendered)").
  void add(const std::string& kind) {
    auto it = counts_.find(kind);
    if (it == counts_.end()) {
      counts_.emplace(kind, 1);
      order_.push_back(kind);
    } else {
      ++it->second;
    }
  }
  /// One line per kind, in the order first met: "<kind> (N occurrences)".
  std::vector<std::string> lines() const {
    std::vector<std::string> out;
    for (const std::string& k : order_) {
      const size_t n = counts_.at(k);
      out.push_back(k + " (" + std::to_string(n) + (n == 1 ? " occurrence)" : " occurrences)"));
    }
    return out;
  }

 private:
  std::map<std::string, size_t> counts_;
  std::vector<std::string> order_;
};

}  // namespace aniclipart::svg::detail
