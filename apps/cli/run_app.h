// The CLI's common ending: parse, run the command's callback, map failures to exit codes
// (0 success, 1 usage error, 2 bad input, 3 internal error) and messages on stderr.
#pragma once

#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>

#include "aniclipart/core/atomic_file.h"
#include "aniclipart/core/error.h"

namespace aniclipart::cli {

/// Runs `app` on the arguments. `extra_catch` may translate further exception types (it rethrows
/// what it does not know); it is called inside the catch of std::exception.
template <typename ExtraCatch>
int run_app(CLI::App& app, int argc, char** argv, ExtraCatch&& extra_catch) {
  aniclipart::core::install_interrupt_cleanup();
  try {
    try {
      app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
      return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
      return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
      return app.exit(e);
    } catch (const CLI::ParseError& e) {
      app.exit(e);
      return 1;
    } catch (const aniclipart::Error& e) {
      std::fprintf(stderr, "aniclipart: error: %s\n", e.what());
      return e.exit_code();
    }
  } catch (const std::exception& e) {
    if (const int code = extra_catch(e)) return code;
    std::fprintf(stderr, "aniclipart: internal error: %s\n", e.what());
    return 3;
  }
  return 0;
}

/// The version line of both binaries.
inline const char* version_text() { return "aniclipart 0.1.0"; }

}  // namespace aniclipart::cli
