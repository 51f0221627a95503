// Studio runs: the animate loop (animate::start_run / resume_run) in one worker thread, a queue for the
// runs started meanwhile, stop/resume, progress events for Server-Sent Events, and exports of finished
// runs. A run folder is an ordinary `aniclipart animate` folder plus studio.json. Private to the studio.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "aniclipart/animate/run.h"
#include "aniclipart/studio/studio.h"
#include "studio/projects.h"
#include "studio/workspace.h"

namespace aniclipart::studio {

/// Thrown when a run cannot start because a model is missing (HTTP 409): the CLI's message.
struct ModelMissing : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class RunManager {
 public:
  /// Reloads the runs of the workspace and starts the worker thread.
  RunManager(const Workspace& workspace, ProjectStore& projects, const StudioOptions& options);
  ~RunManager();

  /// Validates a run request (project, prompt, options as docs/studio.md lists), checks the model, creates
  /// the run folder and queues it. Throws Error(Usage/BadInput) for bad requests, NotFound for an unknown
  /// project, ModelMissing without the model. @return the run view (status "queued").
  nlohmann::json start(const nlohmann::json& request);
  /// {"runs": [...]} newest first; one run's view (NotFound for unknown ids).
  nlohmann::json list() const;
  nlohmann::json view(const std::string& id) const;
  /// Stop: a queued run leaves the queue, a running one stops after its current step (resumable).
  nlohmann::json stop(const std::string& id);
  /// Queues a stopped or failed run again; it continues from its checkpoint. Error(Usage) otherwise.
  nlohmann::json resume(const std::string& id);
  /// The latest preview GIF's path ("" when none yet).
  std::string preview_path(const std::string& id) const;
  /// anim.json of the run (NotFound when it has none yet).
  std::string anim_path(const std::string& id) const;
  /// Exports the run's animation in `format` (an animate --formats name; the PNG and SVG frame folders are
  /// zipped) and returns the file's path, its download name and content type. Cached until anim.json changes.
  struct Export {
    std::string path, filename, content_type;
  };
  Export exported(const std::string& id, const std::string& format);

  /// {"ok": bool, "message": "..."}: whether video-SDS runs can start (the CLI's missing-model text if not).
  nlohmann::json model_status() const;

  /// Events newer than `since` (their sequence numbers are > since), waiting up to `timeout` for one.
  /// Appends "event: run\ndata: {...}\n\n" blocks to `out`; returns the newest sequence number. A client
  /// too far behind (older than the kept history) gets a snapshot of every run instead.
  uint64_t wait_events(uint64_t since, std::string& out, std::chrono::milliseconds timeout);
  /// Wakes event waiters and stops the worker (the running run stops at its next step, resumable).
  void shutdown();
  bool shutting_down() const { return shutdown_; }

 private:
  struct Run;
  void worker();
  void execute(Run& run);
  void publish(const Run& run);  // mu_ held
  void save(const Run& run) const;
  nlohmann::json run_view(const Run& run) const;
  Run& find(const std::string& id) const;  // mu_ held

  const Workspace& ws_;
  ProjectStore& projects_;
  StudioOptions options_;
  mutable std::mutex mu_;
  std::condition_variable queue_cv_, events_cv_;
  std::map<std::string, std::unique_ptr<Run>> runs_;
  std::deque<std::string> queue_;
  std::deque<std::pair<uint64_t, std::string>> events_;  // the last kHistory events
  uint64_t seq_ = 0;
  std::atomic<bool> shutdown_{false};
  std::mutex export_mu_;
  animate::GuidanceCache models_;  // the worker's runs share the loaded model (only the worker uses it)
  std::thread worker_;
};

}  // namespace aniclipart::studio
