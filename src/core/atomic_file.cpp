#include "aniclipart/core/atomic_file.h"

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <mutex>
#include <set>
#include <sstream>
#include <sys/stat.h>
#include <unistd.h>

#include "aniclipart/core/error.h"

namespace aniclipart::core {
namespace {

std::mutex g_mutex;
std::set<std::string>& live_temps() {
  static std::set<std::string> s;
  return s;
}

// Names of temporaries, copied into a fixed buffer the signal handler may read without allocating.
constexpr int kMaxTemps = 16;
char g_temp_names[kMaxTemps][4096];
std::atomic<int> g_temp_used[kMaxTemps];

void register_temp(const std::string& p) {
  std::lock_guard<std::mutex> lock(g_mutex);
  live_temps().insert(p);
  for (int i = 0; i < kMaxTemps; ++i) {
    if (g_temp_used[i].load() == 0 && p.size() < sizeof(g_temp_names[i])) {
      std::memcpy(g_temp_names[i], p.c_str(), p.size() + 1);
      g_temp_used[i].store(1);
      break;
    }
  }
}

void unregister_temp(const std::string& p) {
  std::lock_guard<std::mutex> lock(g_mutex);
  live_temps().erase(p);
  for (int i = 0; i < kMaxTemps; ++i)
    if (g_temp_used[i].load() == 1 && p == g_temp_names[i]) g_temp_used[i].store(0);
}

extern "C" void cleanup_on_signal(int sig) {
  for (int i = 0; i < kMaxTemps; ++i)
    if (g_temp_used[i].load() == 1) unlink(g_temp_names[i]);
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

std::string temp_name_for(const std::string& path) {
  static std::atomic<unsigned> counter{0};
  std::ostringstream os;
  os << path << ".tmp-" << getpid() << "-" << counter++;
  return os.str();
}

std::string errno_text() { return std::strerror(errno); }

}  // namespace

void install_interrupt_cleanup() {
  std::signal(SIGINT, cleanup_on_signal);
  std::signal(SIGTERM, cleanup_on_signal);
}

namespace {

// The process umask, read without changing it (umask(2) can only be read by setting it, which would race
// with files other threads create meanwhile): /proc/self/status "Umask:", else the usual 022.
mode_t current_umask() {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("Umask:", 0) == 0) return static_cast<mode_t>(std::stoul(line.substr(6), nullptr, 8));
  return 022;
}

}  // namespace

void write_via_temp(const std::string& path, const std::function<void(const std::string&)>& produce) {
  const std::string tmp = temp_name_for(path);
  register_temp(tmp);
  try {
    produce(tmp);
  } catch (...) {
    std::remove(tmp.c_str());
    unregister_temp(tmp);
    throw;
  }
  // Libraries that create the file themselves may choose their own mode (giflib: 0600); outputs get the
  // mode of any new file instead, 0666 less the umask (0644 usually), like fopen's.
  ::chmod(tmp.c_str(), static_cast<mode_t>(0666) & ~current_umask());
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = errno_text();
    std::remove(tmp.c_str());
    unregister_temp(tmp);
    throw input_error(path, "cannot write output: " + why);
  }
  unregister_temp(tmp);
}

void write_file_atomic(const std::string& path, const std::string& bytes) {
  write_via_temp(path, [&](const std::string& tmp) {
    FILE* f = std::fopen(tmp.c_str(), "wb");
    if (!f) throw input_error(path, "cannot write output: " + errno_text());
    const size_t n = std::fwrite(bytes.data(), 1, bytes.size(), f);
    const bool ok = n == bytes.size() && std::fflush(f) == 0;
    const std::string why = ok ? "" : errno_text();
    std::fclose(f);
    if (!ok) throw input_error(path, "cannot write output: " + why);
  });
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw input_error(path, "cannot open file: " + errno_text());
  std::ostringstream os;
  os << in.rdbuf();
  if (in.bad()) throw input_error(path, "cannot read file");
  return os.str();
}

}  // namespace aniclipart::core
