// Running the aniclipart binary from tests: exit code, stderr, stdout, and a scratch folder per test
// (CTest runs tests in parallel, so every name includes the test's own name and process id).
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "test_paths.h"

namespace aniclipart::test {

struct CliRun {
  int code = -1;
  std::string out, err;
};

/// "<suite>_<name>_<pid>" of the running test: unique per test, and per process, so two test runs
/// at the same time (two checkouts) do not share scratch files.
inline std::string current_test_id() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return std::string(info->test_suite_name()) + "_" + info->name() + "_" + std::to_string(::getpid());
}

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

/// Runs `cli args` through the shell (args are shell words), capturing stdout and stderr.
inline CliRun run_cli(const std::string& cli, const std::string& args) {
  const std::string base = temp_dir() + "/aniclipart_cli_" + current_test_id();
  const std::string cmd = cli + " " + args + " >" + base + ".out 2>" + base + ".err";
  const int status = std::system(cmd.c_str());
  CliRun r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(base + ".out");
  r.err = slurp(base + ".err");
  std::error_code ignored;
  std::filesystem::remove(base + ".out", ignored);
  std::filesystem::remove(base + ".err", ignored);
  return r;
}

/// The running test's scratch folder, `<tmp>/aniclipart_<prefix>_<test id>`: emptied first unless
/// `clear` is false (for helpers that call it again within one test).
inline std::filesystem::path scratch_dir(const std::string& prefix, bool clear = true) {
  std::filesystem::path d = std::filesystem::path(temp_dir()) / ("aniclipart_" + prefix + "_" + current_test_id());
  if (clear) std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

}  // namespace aniclipart::test
