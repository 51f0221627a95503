// `aniclipart batch jobs.jsonl -o runs/ [animate options as defaults] [--defaults d.json] [--shard K/N]
//  [--slurm …] [--submit]` and `aniclipart batch status runs/ [--json]` (docs/batch.md).
#include <CLI/CLI.hpp>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "aniclipart/batch/batch.h"
#include "aniclipart/batch/job_file.h"
#include "aniclipart/batch/slurm.h"
#include "aniclipart/core/atomic_file.h"
#include "aniclipart/core/error.h"
#include "animate_args.h"
#include "commands.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace aniclipart::cli {
namespace {

struct BatchArgs {
  AnimateArgs animate;  // the batch command's own animate options: defaults for every item
  std::string defaults, shard;
  double lock_timeout = 900;
  bool slurm = false, submit = false;
  batch::SlurmOptions so;
  // status
  std::string status_dir;
  bool json = false;
};

// Options of `animate` the batch sets itself or that make no sense per item.
bool batch_owned(const std::string& name) {
  return name == "input" || name == "--output" || name == "--resume" || name == "--stop-after" ||
         name == "--quiet" || name == "--help";
}

// The animate options given on the batch command line, as job-file keys → JSON values.
json command_line_defaults(CLI::App* cmd) {
  json d = json::object();
  for (const CLI::Option* opt : cmd->get_options()) {
    if (opt->count() == 0 || batch_owned(opt->get_name()) || opt->get_name().rfind("--", 0) != 0) continue;
    const std::string key = opt->get_name().substr(2);
    if (key == "defaults" || key == "shard" || key == "lock-timeout" || key == "slurm" || key == "submit" ||
        key == "partition" || key == "gpus-per-task" || key == "cpus-per-task" || key == "time" ||
        key == "max-parallel" || key == "tasks" || key == "job-name")
      continue;
    if (opt->get_expected_max() == 0) d[key] = true;
    else d[key] = opt->results().empty() ? "" : opt->results().back();
  }
  return d;
}

// An item's arguments parsed exactly as `aniclipart animate` parses its command line.
animate::AnimateOptions parse_item(const batch::JobItem& item) {
  CLI::App app("item");
  AnimateArgs a;
  add_animate_options(&app, a);
  std::vector<std::string> argv{item.input, "--prompt", item.prompt};
  argv.insert(argv.end(), item.args.begin(), item.args.end());
  std::vector<std::string> reversed(argv.rbegin(), argv.rend());  // CLI11 takes them last first
  try {
    app.parse(reversed);
  } catch (const CLI::ExtrasError&) {
    std::string unknown;
    for (const auto& t : item.args)
      if (t.rfind("--", 0) == 0 && !app.get_option_no_throw(t)) unknown += (unknown.empty() ? "" : ", ") + t.substr(2);
    throw usage_error("unknown option(s) " + (unknown.empty() ? std::string("(extra values)") : unknown) +
                      ": keys must be `aniclipart animate` options (their long names without the dashes)");
  } catch (const CLI::ParseError& e) {
    throw usage_error(std::string(e.what()));
  }
  animate::AnimateOptions o = finish_animate_options(a, &app);
  animate::validate_options(o);
  return o;
}

std::string self_executable() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("aniclipart") : p.string();
}

void run_batch_command(BatchArgs& a, CLI::App* cmd) {
  const std::string jobs = a.animate.o.input;
  if (jobs.empty()) throw usage_error("batch: the job file is required (jobs.jsonl or jobs.csv)");
  if (a.animate.output.empty()) throw usage_error("batch: -o/--output RUNS_DIR is required");
  if (!a.animate.resume.empty() || a.animate.stop_after >= 0)
    throw usage_error("batch: --resume and --stop-after are per run; a batch resumes its items by itself");
  json defaults = json::object();
  if (!a.defaults.empty()) {
    defaults = json::parse(core::read_file(a.defaults), nullptr, false);
    if (defaults.is_discarded() || !defaults.is_object())
      throw input_error(a.defaults, "the defaults must be one JSON object with job-file keys");
  }
  const json given = command_line_defaults(cmd);
  for (auto it = given.begin(); it != given.end(); ++it) defaults[it.key()] = it.value();
  const std::vector<batch::JobItem> items = batch::read_job_file(jobs, defaults, [](const batch::JobItem& item) {
    try {
      parse_item(item);
      return std::string();
    } catch (const Error& e) {
      return std::string(e.what());
    }
  });
  const fs::path out = fs::absolute(a.animate.output).lexically_normal();
  if (a.slurm) {
    batch::SlurmOptions so = a.so;
    if (so.log_dir.empty()) so.log_dir = (out / "slurm").string();
    so.command = {self_executable(), "batch", fs::absolute(jobs).lexically_normal().string(), "-o", out.string(), "-q"};
    if (!a.defaults.empty()) {
      so.command.push_back("--defaults");
      so.command.push_back(fs::absolute(a.defaults).lexically_normal().string());
    }
    for (auto it = given.begin(); it != given.end(); ++it) {
      const auto args = batch::option_args(it.key(), it.value());
      so.command.insert(so.command.end(), args.begin(), args.end());
    }
    std::error_code ec;
    fs::create_directories(so.log_dir, ec);
    if (ec) throw input_error(so.log_dir, "cannot create the Slurm log folder: " + ec.message());
    const std::string script = (out / "slurm" / "batch.sbatch").string();
    core::write_file_atomic(script, batch::sbatch_script(so, static_cast<int>(items.size())));
    std::printf("batch: %zu item(s); Slurm script %s\n", items.size(), script.c_str());
    if (a.submit) {
      const std::string id = batch::submit_sbatch(script);
      std::printf("batch: submitted job %s (follow it with `aniclipart batch status %s`)\n", id.c_str(), out.string().c_str());
    } else {
      std::printf("batch: submit it with `sbatch %s` (or add --submit)\n", script.c_str());
    }
    return;
  }
  batch::BatchOptions bo;
  bo.out_dir = out.string();
  bo.shard = batch::shard_from_environment(a.shard.empty() ? batch::Shard{0, 0} : batch::parse_shard(a.shard));
  bo.lock_stale_seconds = a.lock_timeout;
  bo.progress = !a.animate.quiet || std::getenv("SLURM_JOB_ID") != nullptr;  // a Slurm task logs to its .out file
  const batch::BatchResult r = batch::run_batch(items, bo, parse_item);
  std::fprintf(stderr, "batch: shard %d/%d: %d done, %d failed, %d already done, %d held by another process%s\n",
               bo.shard.index, bo.shard.count, r.done, r.failed, r.skipped, r.locked,
               r.interrupted ? "; interrupted (the running item was checkpointed)" : "");
  if (r.interrupted) {
    if (batch::request_requeue()) std::fprintf(stderr, "batch: asked Slurm to requeue this task\n");
    throw Error(ErrorKind::Usage, "batch interrupted; run the same command again to continue");
  }
  if (r.failed > 0)
    throw input_error(out.string(), str_cat(r.failed, " item(s) failed; see `aniclipart batch status ", out.string(), "`"));
}

std::string hms(double s) {
  char b[32];
  const long t = static_cast<long>(s + 0.5);
  std::snprintf(b, sizeof b, "%ld:%02ld:%02ld", t / 3600, (t / 60) % 60, t % 60);
  return b;
}

void run_status(const BatchArgs& a) {
  const batch::BatchSummary s = batch::summarize(a.status_dir);
  if (a.json) {
    json items = json::array();
    for (const auto& i : s.items) items.push_back(batch::status_to_json(i));
    std::printf("%s\n", json{{"items", items},
                             {"done", s.done},
                             {"running", s.running},
                             {"failed", s.failed},
                             {"interrupted", s.interrupted},
                             {"left", s.left},
                             {"hours", s.hours},
                             {"gpu_hours", s.gpu_hours}}
                            .dump(2)
                            .c_str());
    return;
  }
  size_t w = 4;
  for (const auto& i : s.items) w = std::max(w, i.id.size());
  std::printf("%-*s  %-11s  %11s  %9s  %-6s  %s\n", static_cast<int>(w), "item", "state", "steps", "time", "device", "error");
  for (const auto& i : s.items) {
    const std::string steps = std::to_string(i.steps_done) + "/" + std::to_string(i.steps);
    std::printf("%-*s  %-11s  %11s  %9s  %-6s  %s\n", static_cast<int>(w), i.id.c_str(), i.state.c_str(), steps.c_str(),
                hms(i.seconds).c_str(), i.device.c_str(), i.error.substr(0, 120).c_str());
  }
  std::printf("%zu item(s): %d done, %d running, %d failed, %d interrupted, %d left; %.2f h, %.2f GPU-h\n",
              s.items.size(), s.done, s.running, s.failed, s.interrupted, s.left, s.hours, s.gpu_hours);
}

}  // namespace

void add_batch_command(CLI::App& app) {
  auto a = std::make_shared<BatchArgs>();
  CLI::App* cmd = app.add_subcommand("batch", "run a job file of animations (resumable, sharded, or as a Slurm job array)");
  add_animate_options(cmd, a->animate);  // every animate option, as defaults for the items
  cmd->add_option("--defaults", a->defaults, "JSON object of job-file keys applied to every item (the command line wins)");
  cmd->add_option("--shard", a->shard, "run shard K of N (items i with i mod N = K); default: from SLURM_ARRAY_TASK_ID/COUNT");
  cmd->add_option("--lock-timeout", a->lock_timeout, "seconds after which another host's silent item lock is taken over (900)");
  cmd->add_flag("--slurm", a->slurm, "write a Slurm job-array script (OUT/slurm/batch.sbatch) instead of running");
  cmd->add_flag("--submit", a->submit, "with --slurm: submit it with sbatch and print the job id");
  cmd->add_option("--partition", a->so.partition, "Slurm partition");
  cmd->add_option("--gpus-per-task", a->so.gpus_per_task, "GPUs per array task (GRES gpu:N; 0 = CPU only; 1)");
  cmd->add_option("--cpus-per-task", a->so.cpus_per_task, "CPUs per array task");
  cmd->add_option("--time", a->so.time, "time limit per task (01:00:00)");
  cmd->add_option("--max-parallel", a->so.max_parallel, "at most this many tasks at once (%M)");
  cmd->add_option("--tasks", a->so.tasks, "array size (shards); default: one per item");
  cmd->add_option("--job-name", a->so.job_name, "Slurm job name (aniclipart-batch)");
  CLI::App* status = cmd->add_subcommand("status", "the table of a batch folder: done/running/failed/left, steps, time, GPU-hours");
  status->add_option("runs", a->status_dir, "the batch's output folder")->required();
  status->add_flag("--json", a->json, "JSON instead of a table");
  status->callback([a] { run_status(*a); });
  cmd->callback([a, cmd, status] {
    if (status->parsed()) return;
    run_batch_command(*a, cmd);
  });
}

}  // namespace aniclipart::cli
