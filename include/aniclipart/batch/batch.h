// Running a job file: every item into <out>/<id>/ (an ordinary animate run folder), done items skipped,
// interrupted ones resumed from their checkpoint, failures recorded in <out>/<id>/status.json while the
// batch goes on; sharding over processes (--shard K/N or a Slurm job array) with a lock file per item.
#pragma once

#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "aniclipart/animate/animate_options.h"
#include "aniclipart/batch/job_file.h"

namespace aniclipart::batch {

/// Which items a process runs: item i (0-based, in file order) belongs to shard i mod count.
struct Shard {
  int index = 0, count = 1;
};

/// "K/N" → {K, N} with 0 ≤ K < N. Throws Error(Usage) otherwise.
Shard parse_shard(const std::string& text);

/// The shard of this process: `given` when set (count > 0), else SLURM_ARRAY_TASK_ID of
/// SLURM_ARRAY_TASK_COUNT when both are set (ids counted from SLURM_ARRAY_TASK_MIN), else 0/1.
Shard shard_from_environment(const Shard& given);

/// The item indices of `shard` among `count` items.
std::vector<size_t> shard_items(size_t count, const Shard& shard);

/// An item's lock: <dir>/lock holds "host pid heartbeat-time". A lock is taken over when its process is
/// gone (same host, no such pid) or its heartbeat is older than `stale_seconds` (another host, or a frozen
/// process). Creation is atomic (O_EXCL); take-over renames a fresh lock over the stale one.
class ItemLock {
 public:
  /// Tries to take the lock of run folder `dir` (created when missing). False when a live holder has it.
  bool acquire(const std::string& dir, double stale_seconds);
  /// Refreshes the heartbeat (call every step; cheap).
  void heartbeat();
  /// Removes the lock file if this process holds it.
  void release();
  ~ItemLock() { release(); }
  bool held() const { return !path_.empty(); }

 private:
  std::string path_;
};

/// The state of one item (status.json).
struct ItemStatus {
  std::string id, state = "left";  ///< left | running | done | failed | interrupted
  std::string error;
  int64_t steps_done = 0, steps = 0;
  double seconds = 0;              ///< wall time spent in this item, over all attempts
  std::string started, finished;   ///< ISO 8601 UTC of the last attempt
  std::string device, host;
  int attempts = 0;
};

nlohmann::json status_to_json(const ItemStatus& s);
ItemStatus status_from_json(const nlohmann::json& j);
/// <dir>/status.json, or an ItemStatus with state "left" when the item never ran. Throws for a corrupt file.
ItemStatus read_status(const std::string& dir);

struct BatchOptions {
  std::string out_dir;
  Shard shard;
  double lock_stale_seconds = 900;
  bool progress = true;  ///< one line per item and the batch's ETA on stderr
};

/// An item's animate options: from its arguments (the CLI parses them as `animate` does).
using ItemOptions = std::function<animate::AnimateOptions(const JobItem&)>;

struct BatchResult {
  int done = 0, failed = 0, skipped = 0, locked = 0;  ///< skipped: already done; locked: held by another process
  bool interrupted = false;                           ///< SIGINT/SIGTERM: the running item was checkpointed
};

/// Runs this shard's items in order. Models are loaded once per process (animate::GuidanceCache). Ctrl-C /
/// SIGTERM checkpoints the running item (state "interrupted") and stops. Throws only for setup errors (the
/// output folder cannot be created); an item's failure is recorded and the batch goes on.
BatchResult run_batch(const std::vector<JobItem>& items, const BatchOptions& options, const ItemOptions& item_options);

/// The table of a batch folder: every <out>/*/status.json (and run folders without one: "left").
struct BatchSummary {
  std::vector<ItemStatus> items;
  int done = 0, running = 0, failed = 0, interrupted = 0, left = 0;
  double gpu_hours = 0;  ///< wall hours of items that ran on a CUDA device
  double hours = 0;      ///< wall hours of all items
};
BatchSummary summarize(const std::string& out_dir);

}  // namespace aniclipart::batch
