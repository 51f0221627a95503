// aniclipart — the command-line tool's front. render, inspect, normalize and --version run here, in
// a process without LibTorch that starts in milliseconds; rig is handed to aniclipart-rig (CGAL and
// OpenCV, still no LibTorch), export to aniclipart-export (the same plus Eigen and the video
// libraries, no LibTorch), every other command to aniclipart-full — by exec, with the same
// arguments, so each behaves exactly as if called directly. The binaries are found beside this one
// (or through $ANICLIPART_RIG, $ANICLIPART_EXPORT, $ANICLIPART_FULL). Built with
// ANICLIPART_LAUNCHER_RIG or ANICLIPART_LAUNCHER_EXPORT, this file is aniclipart-rig or
// aniclipart-export.
#include <CLI/CLI.hpp>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "commands.h"
#include "run_app.h"

namespace {

// The binary `name` beside this one (or $env_override).
std::string sibling(const char* name, const char* env_override) {
  if (const char* env = std::getenv(env_override); env && *env) return env;
  char self[PATH_MAX];
  const ssize_t n = ::readlink("/proc/self/exe", self, sizeof(self) - 1);
  if (n <= 0) return name;  // found on the PATH by execvp
  self[n] = 0;
  std::string dir(self);
  dir.resize(dir.rfind('/') + 1);
  return dir + name;
}

[[noreturn]] void hand_over(const std::string& binary, char** argv) {
  // LibTorch parallelises on its own threads and calls BLAS from them; a multi-threaded OpenBLAS
  // (Debian's pthread build) under that oversubscribes the cores (its FAQ: use one thread in a
  // threaded program; a tiny-model batch item ran 1.7x slower without this) and gives other last
  // bits than the single-threaded BLAS the tests use. OpenBLAS reads this when it loads, so it is
  // set before the exec (unless the user set it).
  ::setenv("OPENBLAS_NUM_THREADS", "1", /*overwrite=*/0);
  ::execvp(binary.c_str(), argv);
  std::fprintf(stderr, "aniclipart: internal error: cannot run %s (%s); it is built and installed beside aniclipart\n",
               binary.c_str(), std::strerror(errno));
  std::exit(3);
}

}  // namespace

int main(int argc, char** argv) {
  const std::string first = argc > 1 ? argv[1] : "";
  CLI::App app{"aniclipart: text-guided animation of static clipart (SVG, PNG)", "aniclipart"};
  app.require_subcommand(1);
  app.set_version_flag("--version", aniclipart::cli::version_text());
#if defined(ANICLIPART_LAUNCHER_RIG)
  // aniclipart-rig: rigging needs CGAL and OpenCV but no LibTorch.
  if (first != "rig") hand_over(sibling("aniclipart-full", "ANICLIPART_FULL"), argv);
  aniclipart::cli::add_rig_command(app);
#elif defined(ANICLIPART_LAUNCHER_EXPORT)
  // aniclipart-export: playback on plain arrays (Eigen) and the encoders, no LibTorch.
  if (first != "export") hand_over(sibling("aniclipart-full", "ANICLIPART_FULL"), argv);
  aniclipart::cli::add_export_command(app);
#else
  if (first == "rig") hand_over(sibling("aniclipart-rig", "ANICLIPART_RIG"), argv);
  if (first == "export") hand_over(sibling("aniclipart-export", "ANICLIPART_EXPORT"), argv);
  if (!(first == "render" || first == "inspect" || first == "normalize" || first == "--version"))
    hand_over(sibling("aniclipart-full", "ANICLIPART_FULL"), argv);
  aniclipart::cli::add_render_command(app);
  aniclipart::cli::add_inspect_command(app);
  aniclipart::cli::add_normalize_command(app);
#endif
  return aniclipart::cli::run_app(app, argc, argv, [](const std::exception&) { return 0; });
}
