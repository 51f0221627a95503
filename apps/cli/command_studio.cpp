// `aniclipart studio`: serves the local web app (docs/studio.md) until Ctrl-C / SIGTERM.
#include <CLI/CLI.hpp>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <thread>

#include "aniclipart/core/error.h"
#include "aniclipart/studio/studio.h"
#include "commands.h"

namespace aniclipart::cli {
namespace {

volatile std::sig_atomic_t g_quit = 0;
extern "C" void on_quit(int) { g_quit = 1; }

struct StudioArgs {
  studio::StudioOptions o;
  double max_upload_mb = 8;
  bool open = false;
};

void run_studio(const StudioArgs& a) {
  studio::StudioOptions o = a.o;
  if (o.workspace.empty()) o.workspace = "aniclipart-studio";
  if (!(a.max_upload_mb > 0 && a.max_upload_mb <= 1024)) throw usage_error("--max-upload-mb must be in (0, 1024]");
  o.max_upload_bytes = static_cast<size_t>(a.max_upload_mb * 1024 * 1024);
  studio::StudioServer server(o);
  const int port = server.start();
  (void)port;
  std::printf("studio: listening on %s\n", server.url().c_str());
  std::fflush(stdout);
  if (a.open) {
    const std::string cmd = "xdg-open '" + server.url() + "' >/dev/null 2>&1 &";
    if (std::system(cmd.c_str()) != 0) std::fprintf(stderr, "studio: could not open a browser; visit %s\n", server.url().c_str());
  }
  g_quit = 0;
  std::signal(SIGINT, on_quit);
  std::signal(SIGTERM, on_quit);
  while (!g_quit) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  std::fprintf(stderr, "studio: stopping (a running run is saved and can be resumed)\n");
  server.stop();
}

}  // namespace

void add_studio_command(CLI::App& app) {
  auto a = std::make_shared<StudioArgs>();
  CLI::App* cmd = app.add_subcommand("studio", "the local web app: open a clipart, fix its rig, pose it, run and export animations");
  cmd->add_option("--port", a->o.port, "port to listen on (8080; 0 = any free port)")->check(CLI::Range(0, 65535));
  cmd->add_option("--host", a->o.host, "address to bind (127.0.0.1: this machine only)");
  cmd->add_option("--workspace", a->o.workspace, "folder for projects and runs (./aniclipart-studio)");
  cmd->add_option("--model", a->o.model, "text-to-video model for runs (as animate --model; default $ANICLIPART_MODEL, the HF cache)");
  cmd->add_option("--image-model", a->o.image_model, "Stable Diffusion 1.x folder for image-sds runs");
  cmd->add_option("--xclip", a->o.xclip_model, "X-CLIP folder for xclip runs");
  cmd->add_option("--max-upload-mb", a->max_upload_mb, "largest accepted upload or request body, MiB (8)");
  cmd->add_flag("--open", a->open, "open the page in the default browser");
  cmd->add_flag("--log", a->o.log, "log every request and run state change on stderr");
  cmd->callback([a] { run_studio(*a); });
}

}  // namespace aniclipart::cli
