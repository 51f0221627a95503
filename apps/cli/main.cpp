// aniclipart-full — every command of the command-line tool (the `aniclipart` front, launcher.cpp,
// runs the LibTorch-free ones itself and hands the others here). Exit codes: 0 success, 1 usage
// error, 2 bad input, 3 internal error.
#include <ATen/Parallel.h>
#include <c10/util/Exception.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <thread>

#include "aniclipart/core/atomic_file.h"
#include "aniclipart/core/error.h"
#include "commands.h"
#include "run_app.h"

namespace {
// LibTorch defaults to one thread per physical core (1 on a 2-vCPU machine); use every CPU unless
// ANICLIPART_THREADS says otherwise.
void configure_threads() {
  const char* t = std::getenv("ANICLIPART_THREADS");
  const int n = t ? std::atoi(t) : static_cast<int>(std::thread::hardware_concurrency());
  at::set_num_threads(std::max(1, n));
}
}  // namespace

int main(int argc, char** argv) {
  configure_threads();
  CLI::App app{"aniclipart: text-guided animation of static clipart (SVG, PNG)", "aniclipart"};
  app.require_subcommand(1);
  app.set_version_flag("--version", aniclipart::cli::version_text());
  aniclipart::cli::add_render_command(app);
  aniclipart::cli::add_inspect_command(app);
  aniclipart::cli::add_normalize_command(app);
  aniclipart::cli::add_dev_commands(app);
  aniclipart::cli::add_pose_command(app);
  aniclipart::cli::add_rig_command(app);
#ifdef ANICLIPART_CLI_HAS_EXPORT
  aniclipart::cli::add_export_command(app);
#endif
#ifdef ANICLIPART_CLI_HAS_EVAL
  aniclipart::cli::add_eval_command(app);
#endif
#ifdef ANICLIPART_CLI_HAS_BATCH
  aniclipart::cli::add_batch_command(app);
#endif
#ifdef ANICLIPART_CLI_HAS_STUDIO
  aniclipart::cli::add_studio_command(app);
#endif
#ifdef ANICLIPART_CLI_HAS_ANIMATE
  aniclipart::cli::add_animate_command(app);
#endif
  return aniclipart::cli::run_app(app, argc, argv, [](const std::exception& e) {
    if (const auto* c10 = dynamic_cast<const c10::Error*>(&e)) {
      // LibTorch's own failures: its message without the C++ backtrace (which means nothing to users).
      std::fprintf(stderr, "aniclipart: internal error (LibTorch): %s\n", c10->what_without_backtrace());
      return 3;
    }
    return 0;
  });
}
