// `aniclipart studio`: a local web app (one page and a JSON API, docs/studio.md) where a designer opens a
// clipart, fixes its rig, poses it, runs the animate loop and downloads the results. The HTTP server is
// cpp-httplib; the page's files are embedded in the binary. Everything the server reads or writes lies
// inside the workspace folder.
#pragma once

#include <cstddef>
#include <memory>
#include <string>

namespace aniclipart::studio {

struct StudioOptions {
  std::string host = "127.0.0.1";   ///< the address to bind; loopback unless the user says otherwise
  int port = 8080;                  ///< 0: any free port (StudioServer::start returns it)
  std::string workspace;            ///< projects/ and runs/ live here (created when missing); required
  std::string model;                ///< text-to-video model for runs (as animate --model; empty: $ANICLIPART_MODEL, cache)
  std::string image_model;          ///< Stable Diffusion folder for --loss image-sds runs
  std::string xclip_model;          ///< X-CLIP folder for --loss xclip runs
  size_t max_upload_bytes = 8u << 20;  ///< larger uploads and request bodies get HTTP 413
  bool log = false;                 ///< one stderr line per request and per run state change
};

/// The server. start() binds and serves on background threads; the destructor stops it.
class StudioServer {
 public:
  /// Opens (creates) the workspace and reloads the runs found there (a run that was running when the
  /// server last stopped becomes "stopped" when it has a checkpoint, else "failed"). Throws
  /// aniclipart::Error(BadInput) naming the workspace when it cannot be created or read.
  explicit StudioServer(const StudioOptions& options);
  ~StudioServer();
  StudioServer(const StudioServer&) = delete;
  StudioServer& operator=(const StudioServer&) = delete;

  /// Binds host:port and starts serving. @return the port (the chosen one for port 0). Throws
  /// Error(Usage) when the address cannot be bound.
  int start();
  /// Stops accepting requests, asks the running animate run to stop at its next step (it is saved
  /// resumable), and joins the threads. Idempotent.
  void stop();
  /// "http://host:port/" (after start).
  std::string url() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace aniclipart::studio
