// Atomic file output: write to a temporary file beside the target, then rename over it, so that a
// failure or an interruption never leaves a truncated or partial output file behind.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace aniclipart::core {

/// Writes `bytes` to `path` atomically. Throws Error(BadInput) naming `path` if it cannot be written
/// (missing directory, no permission, disk full).
void write_file_atomic(const std::string& path, const std::string& bytes);

/// Calls `produce(tmp_path)` to write a temporary file next to `path`, then renames it to `path`.
/// If `produce` throws, the temporary file is removed and the exception is rethrown; `path` is untouched.
/// Use for libraries that insist on writing to a file name themselves (giflib, libav).
void write_via_temp(const std::string& path, const std::function<void(const std::string& tmp_path)>& produce);

/// Reads a whole file. Throws Error(BadInput) naming `path` when it is missing or unreadable.
std::string read_file(const std::string& path);

/// Temporary files created by write_via_temp that are still open; removed on SIGINT/SIGTERM by the
/// handler that install_interrupt_cleanup() installs.
void install_interrupt_cleanup();

}  // namespace aniclipart::core
