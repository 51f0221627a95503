#include "aniclipart/batch/batch.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <set>

#include "aniclipart/animate/run.h"
#include "aniclipart/core/atomic_file.h"
#include "aniclipart/core/error.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace aniclipart::batch {

namespace {

std::string now_iso() {
  const std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

std::string host_name() {
  char buf[256] = {0};
  if (gethostname(buf, sizeof buf - 1) != 0) return "unknown";
  return buf;
}

bool is_file(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}

int env_int(const char* name, int fallback) {
  const char* v = std::getenv(name);
  if (!v || !*v) return fallback;
  try {
    return std::stoi(v);
  } catch (const std::exception&) {
    return fallback;
  }
}

void write_status(const fs::path& dir, const ItemStatus& s) {
  core::write_file_atomic((dir / "status.json").string(), status_to_json(s).dump(2) + "\n");
}

std::string clock_text(double seconds) {
  if (!(seconds >= 0)) return "?";
  const long s = static_cast<long>(seconds + 0.5);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", s / 3600, (s / 60) % 60, s % 60);
  return buf;
}

}  // namespace

Shard parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  Shard s;
  try {
    if (slash == std::string::npos) throw std::invalid_argument("no slash");
    size_t a = 0, b = 0;
    s.index = std::stoi(text.substr(0, slash), &a);
    s.count = std::stoi(text.substr(slash + 1), &b);
    if (a != slash || b != text.size() - slash - 1) throw std::invalid_argument("trailing");
  } catch (const std::exception&) {
    throw usage_error("--shard must be K/N (e.g. 0/4), got '" + text + "'");
  }
  if (s.count < 1 || s.index < 0 || s.index >= s.count)
    throw usage_error("--shard K/N needs 0 <= K < N, got '" + text + "'");
  return s;
}

Shard shard_from_environment(const Shard& given) {
  if (given.count > 0 && !(given.index == 0 && given.count == 1)) return given;
  const int id = env_int("SLURM_ARRAY_TASK_ID", -1), count = env_int("SLURM_ARRAY_TASK_COUNT", -1);
  if (id >= 0 && count > 0) {
    const int min = env_int("SLURM_ARRAY_TASK_MIN", 0);
    Shard s{id - min, count};
    if (s.index < 0 || s.index >= s.count)
      throw usage_error(str_cat("SLURM_ARRAY_TASK_ID ", id, " is outside the array (min ", min, ", count ", count, ")"));
    return s;
  }
  return given.count > 0 ? given : Shard{};
}

std::vector<size_t> shard_items(size_t count, const Shard& shard) {
  std::vector<size_t> out;
  for (size_t i = static_cast<size_t>(shard.index); i < count; i += static_cast<size_t>(shard.count)) out.push_back(i);
  return out;
}

// ---- locks ----------------------------------------------------------------------------------------------

bool ItemLock::acquire(const std::string& dir, double stale_seconds) {
  release();
  std::error_code ec;
  fs::create_directories(dir, ec);
  const std::string path = (fs::path(dir) / "lock").string();
  const std::string me = str_cat(host_name(), " ", ::getpid(), " ", std::time(nullptr), "\n");
  for (int attempt = 0; attempt < 2; ++attempt) {
    const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0644);
    if (fd >= 0) {
      const ssize_t n = ::write(fd, me.data(), me.size());
      ::close(fd);
      if (n != static_cast<ssize_t>(me.size())) {
        ::unlink(path.c_str());
        return false;
      }
      path_ = path;
      return true;
    }
    // Held: by a live process?
    std::ifstream in(path);
    std::string host;
    long pid = 0;
    long long beat = 0;
    in >> host >> pid >> beat;
    struct stat st {};
    const bool exists = ::stat(path.c_str(), &st) == 0;
    if (!exists) continue;  // released meanwhile: try again
    const double age = std::difftime(std::time(nullptr), st.st_mtime);
    const bool gone = host == host_name() && pid > 0 && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH;
    const bool mine = host == host_name() && pid == ::getpid();
    if (!(gone || mine || age > stale_seconds || host.empty())) return false;
    // Stale: replace it atomically with ours (a rival taking over at the same instant renames too; the
    // last rename wins and the loser sees a foreign pid below).
    const std::string tmp = path + "." + std::to_string(::getpid());
    core::write_file_atomic(tmp, me);
    if (std::rename(tmp.c_str(), path.c_str()) != 0) return false;
    std::ifstream check(path);
    std::string h2;
    long p2 = 0;
    check >> h2 >> p2;
    if (h2 == host_name() && p2 == ::getpid()) {
      path_ = path;
      return true;
    }
    return false;
  }
  return false;
}

void ItemLock::heartbeat() {
  if (path_.empty()) return;
  ::utimensat(AT_FDCWD, path_.c_str(), nullptr, 0);
}

void ItemLock::release() {
  if (path_.empty()) return;
  ::unlink(path_.c_str());
  path_.clear();
}

// ---- status -------------------------------------------------------------------------------------------

json status_to_json(const ItemStatus& s) {
  json j{{"format", "aniclipart-batch-item"}, {"id", s.id}, {"state", s.state}, {"steps_done", s.steps_done},
         {"steps", s.steps}, {"seconds", s.seconds}, {"started", s.started}, {"finished", s.finished},
         {"device", s.device}, {"host", s.host}, {"attempts", s.attempts}};
  if (!s.error.empty()) j["error"] = s.error;
  return j;
}

ItemStatus status_from_json(const json& j) {
  ItemStatus s;
  s.id = j.value("id", "");
  s.state = j.value("state", "left");
  s.error = j.value("error", "");
  s.steps_done = j.value("steps_done", int64_t{0});
  s.steps = j.value("steps", int64_t{0});
  s.seconds = j.value("seconds", 0.0);
  s.started = j.value("started", "");
  s.finished = j.value("finished", "");
  s.device = j.value("device", "");
  s.host = j.value("host", "");
  s.attempts = j.value("attempts", 0);
  return s;
}

ItemStatus read_status(const std::string& dir) {
  const fs::path p = fs::path(dir) / "status.json";
  if (!is_file(p)) {
    ItemStatus s;
    s.id = fs::path(dir).filename().string();
    return s;
  }
  try {
    return status_from_json(json::parse(core::read_file(p.string())));
  } catch (const json::exception& e) {
    throw input_error(p.string(), std::string("not a batch status file: ") + e.what());
  }
}

// ---- running ------------------------------------------------------------------------------------------

BatchResult run_batch(const std::vector<JobItem>& items, const BatchOptions& o, const ItemOptions& item_options) {
  const fs::path out = fs::absolute(o.out_dir).lexically_normal();
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) throw input_error(out.string(), "cannot create the batch folder: " + ec.message());
  // The item list, so that `batch status` can show the items nobody started yet.
  {
    json ids = json::array();
    std::set<std::string> known;
    if (is_file(out / "batch.json")) {
      try {
        const json list = json::parse(core::read_file((out / "batch.json").string()));
        for (const auto& id : list.at("items"))
          if (known.insert(id.get<std::string>()).second) ids.push_back(id);
      } catch (const std::exception&) {
      }
    }
    for (const auto& it : items)
      if (known.insert(it.id).second) ids.push_back(it.id);
    core::write_file_atomic((out / "batch.json").string(),
                            json{{"format", "aniclipart-batch"}, {"items", ids}}.dump(2) + "\n");
  }
  const std::vector<size_t> mine = shard_items(items.size(), o.shard);
  BatchResult res;
  animate::GuidanceCache models;  // one model load serves every item of this process
  const auto t_batch = std::chrono::steady_clock::now();
  int ran = 0;
  for (size_t k = 0; k < mine.size(); ++k) {
    const JobItem& item = items[mine[k]];
    const fs::path dir = out / item.id;
    ItemStatus st = read_status(dir.string());
    st.id = item.id;
    if (st.state == "done" && is_file(dir / "anim.json")) {
      ++res.skipped;
      continue;
    }
    ItemLock lock;
    if (!lock.acquire(dir.string(), o.lock_stale_seconds)) {
      ++res.locked;
      if (o.progress) std::fprintf(stderr, "batch: %s is being run by another process; skipped\n", item.id.c_str());
      continue;
    }
    const auto t0 = std::chrono::steady_clock::now();
    st.state = "running";
    st.error.clear();
    st.started = now_iso();
    st.finished.clear();
    st.host = host_name();
    ++st.attempts;
    animate::RunControl control;
    control.progress = false;
    control.models = &models;
    control.on_step = [&](const animate::StepReport& r, const animate::AnimationOptimizer&) {
      lock.heartbeat();
      st.steps_done = r.step + 1;
    };
    std::string outcome;
    try {
      animate::AnimateOptions opt = item_options(item);
      st.steps = opt.steps;
      st.device = opt.device;
      write_status(dir, st);
      if (o.progress)
        std::fprintf(stderr, "batch: [%zu/%zu] %s: %s\n", k + 1, mine.size(), item.id.c_str(),
                     is_file(dir / "checkpoint.json") ? "resuming" : "starting");
      const animate::RunResult r = is_file(dir / "config.json") ? animate::resume_run(dir.string(), control)
                                                                : animate::start_run(opt, dir.string(), control);
      st.steps_done = r.steps_done;
      st.state = r.complete ? "done" : "interrupted";
    } catch (const std::exception& e) {
      st.state = "failed";
      st.error = e.what();
    }
    st.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    st.finished = now_iso();
    try {
      write_status(dir, st);
    } catch (const std::exception&) {
    }
    lock.release();
    ++ran;
    if (st.state == "done") ++res.done;
    if (st.state == "failed") ++res.failed;
    if (o.progress) {
      const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_batch).count();
      const size_t left = mine.size() - k - 1;
      std::fprintf(stderr, "batch: %s %s%s%s — done %d, failed %d, skipped %d, left %zu, ETA %s\n", item.id.c_str(),
                   st.state.c_str(), st.error.empty() ? "" : ": ", st.error.substr(0, 300).c_str(), res.done,
                   res.failed, res.skipped, left, clock_text(ran > 0 ? elapsed / ran * left : -1).c_str());
    }
    if (st.state == "interrupted") {
      res.interrupted = true;
      break;
    }
  }
  return res;
}

BatchSummary summarize(const std::string& out_dir) {
  const fs::path out(out_dir);
  std::error_code ec;
  if (!fs::is_directory(out, ec)) throw input_error(out_dir, "not a batch folder");
  std::vector<std::string> ids;
  std::set<std::string> known;
  if (is_file(out / "batch.json")) {
    try {
      const json list = json::parse(core::read_file((out / "batch.json").string()));
      for (const auto& id : list.at("items"))
        if (known.insert(id.get<std::string>()).second) ids.push_back(id.get<std::string>());
    } catch (const std::exception& e) {
      throw input_error((out / "batch.json").string(), std::string("not a batch list: ") + e.what());
    }
  }
  std::vector<std::string> extra;
  for (const auto& e : fs::directory_iterator(out, ec))
    if (e.is_directory() && is_file(e.path() / "status.json") && !known.count(e.path().filename().string()))
      extra.push_back(e.path().filename().string());
  std::sort(extra.begin(), extra.end());
  ids.insert(ids.end(), extra.begin(), extra.end());
  if (ids.empty()) throw input_error(out_dir, "no batch here (no batch.json and no item status files)");
  BatchSummary sum;
  for (const auto& id : ids) {
    ItemStatus s = read_status((out / id).string());
    s.id = id;
    if (s.state == "running") {
      // A holder that died leaves "running": say so by its lock.
      const fs::path lock = out / id / "lock";
      if (!is_file(lock)) s.state = "interrupted";
    }
    if (s.state == "done") ++sum.done;
    else if (s.state == "running") ++sum.running;
    else if (s.state == "failed") ++sum.failed;
    else if (s.state == "interrupted") ++sum.interrupted;
    else ++sum.left;
    sum.hours += s.seconds / 3600;
    if (s.device.rfind("cuda", 0) == 0) sum.gpu_hours += s.seconds / 3600;
    sum.items.push_back(std::move(s));
  }
  return sum;
}

}  // namespace aniclipart::batch
