// aniclipart — the command-line tool's front. The commands that need no LibTorch (render,
// inspect, normalize, rig, --version) run here, in a process that starts in milliseconds; every other
// command is handed to aniclipart-full (beside this binary, or $ANICLIPART_FULL) by exec, with the
// same arguments, so it behaves exactly as if called directly.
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

std::string full_binary() {
  if (const char* env = std::getenv("ANICLIPART_FULL"); env && *env) return env;
  char self[PATH_MAX];
  const ssize_t n = ::readlink("/proc/self/exe", self, sizeof(self) - 1);
  if (n <= 0) return "aniclipart-full";  // found on the PATH by execvp
  self[n] = 0;
  std::string dir(self);
  dir.resize(dir.rfind('/') + 1);
  return dir + "aniclipart-full";
}

bool runs_here(const char* first) {
  const std::string a = first ? first : "";
  return a == "render" || a == "inspect" || a == "normalize" || a == "rig" || a == "--version";
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || !runs_here(argv[1])) {
    const std::string full = full_binary();
    ::execvp(full.c_str(), argv);
    std::fprintf(stderr, "aniclipart: internal error: cannot run %s (%s); it is built and installed beside aniclipart\n",
                 full.c_str(), std::strerror(errno));
    return 3;
  }
  CLI::App app{"aniclipart: text-guided animation of static clipart (SVG, PNG)", "aniclipart"};
  app.require_subcommand(1);
  app.set_version_flag("--version", aniclipart::cli::version_text());
  aniclipart::cli::add_render_command(app);
  aniclipart::cli::add_inspect_command(app);
  aniclipart::cli::add_normalize_command(app);
  aniclipart::cli::add_rig_command(app);
  return aniclipart::cli::run_app(app, argc, argv, [](const std::exception&) { return 0; });
}
