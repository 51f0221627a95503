// Progress reporting for long work, on stderr: "label [####....] step/total  key=value …  1.2 it/s  ETA 0:42".
#pragma once

#include <chrono>
#include <string>
#include <utility>
#include <vector>

namespace aniclipart::core {

/// Prints a one-line progress bar on stderr, redrawn in place on a terminal and as plain lines
/// (at most one every `min_interval_s` seconds) when stderr is not a terminal.
class Progress {
 public:
  Progress(std::string label, long total, double min_interval_s = 1.0);
  /// Reports that `done` of `total` steps are complete; `values` are printed as key=value.
  void update(long done, const std::vector<std::pair<std::string, double>>& values = {});
  /// Prints the final line (elapsed time) and a newline.
  void finish();
  /// Seconds since construction.
  double elapsed_s() const;

 private:
  std::string label_;
  long total_;
  double min_interval_s_;
  bool tty_;
  bool finished_ = false;
  long done_ = 0;
  std::chrono::steady_clock::time_point start_, last_print_;
};

/// Formats seconds as H:MM:SS or M:SS.
std::string format_duration(double seconds);

}  // namespace aniclipart::core
