#include "aniclipart/core/progress.h"

#include <cmath>
#include <cstdio>
#include <unistd.h>

namespace aniclipart::core {

std::string format_duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const long s = static_cast<long>(std::lround(seconds));
  char buf[32];
  if (s >= 3600)
    std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", s / 3600, (s / 60) % 60, s % 60);
  else
    std::snprintf(buf, sizeof buf, "%ld:%02ld", s / 60, s % 60);
  return buf;
}

Progress::Progress(std::string label, long total, double min_interval_s)
    : label_(std::move(label)),
      total_(total),
      min_interval_s_(min_interval_s),
      tty_(isatty(STDERR_FILENO) != 0),
      start_(std::chrono::steady_clock::now()),
      last_print_(start_ - std::chrono::hours(1)) {}

double Progress::elapsed_s() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void Progress::update(long done, const std::vector<std::pair<std::string, double>>& values) {
  done_ = done;
  const auto now = std::chrono::steady_clock::now();
  const bool last = done >= total_;
  if (!last && std::chrono::duration<double>(now - last_print_).count() < (tty_ ? 0.1 : min_interval_s_)) return;
  last_print_ = now;
  const double el = elapsed_s();
  const double rate = el > 0 ? done / el : 0;
  const double eta = rate > 0 ? (total_ - done) / rate : NAN;
  const int width = 24;
  const int filled = total_ > 0 ? static_cast<int>(width * static_cast<double>(done) / total_) : 0;
  std::string bar(static_cast<size_t>(filled), '#');
  bar.append(static_cast<size_t>(width - filled), '.');
  std::string kv;
  for (const auto& [k, v] : values) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "  %s=%.4g", k.c_str(), v);
    kv += buf;
  }
  std::fprintf(stderr, "%s%s [%s] %ld/%ld%s  %.2f it/s  ETA %s%s", tty_ ? "\r\033[K" : "", label_.c_str(),
               bar.c_str(), done, total_, kv.c_str(), rate, format_duration(eta).c_str(), tty_ ? "" : "\n");
  std::fflush(stderr);
}

void Progress::finish() {
  if (finished_) return;
  finished_ = true;
  std::fprintf(stderr, "%s%s done: %ld steps in %s\n", tty_ ? "\r\033[K" : "", label_.c_str(), done_,
               format_duration(elapsed_s()).c_str());
}

}  // namespace aniclipart::core
