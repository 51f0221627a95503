// Batch job files: one animation per line. `.jsonl`: one JSON object per line (blank lines and lines starting
// with '#' skipped); `.csv`: a header row naming the keys, then one row per item (RFC 4180 quoting). Keys:
// `id`, `input` (an SVG/PNG path, relative to the job file), `prompt`, and any `aniclipart animate` option
// under its long name without the dashes ("frames": 24, "render-size": 256, "formats": "gif,lottie",
// flags as true). docs/batch.md.
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace aniclipart::batch {

/// One item of a job file, defaults applied.
struct JobItem {
  std::string id;      ///< [A-Za-z0-9._-]{1,100}, unique in the file: the run folder's name
  std::string input;   ///< absolute path of the clipart
  std::string prompt;  ///< the text prompt
  /// The item's animate options as command-line arguments ("--frames", "24", "--no-skeleton", …), in key order.
  std::vector<std::string> args;
  int line = 0;        ///< 1-based line (row) in the job file
};

/// Checks one item's options (e.g. by parsing them as `animate` would); returns "" or what is wrong.
using ItemCheck = std::function<std::string(const JobItem&)>;

/// Reads and validates a whole job file before anything runs. `defaults` (a JSON object with the same keys,
/// may be empty) fills what an item leaves out; "id" and "input" cannot have defaults. Every problem of
/// every line — malformed line, missing or duplicate id, missing input file, missing prompt, an option
/// `check` rejects — is collected, and one Error(BadInput) naming the file lists them all ("line 3: …").
/// Throws the same for an empty file.
std::vector<JobItem> read_job_file(const std::string& path, const nlohmann::json& defaults, const ItemCheck& check);

/// The arguments of one JSON value under `key`: true → {"--key"}, false/null → {}, a number or string →
/// {"--key", "text"}, an array → {"--key", "a,b,c"}. Objects are refused (Error(BadInput) naming `key`).
std::vector<std::string> option_args(const std::string& key, const nlohmann::json& value);

}  // namespace aniclipart::batch
