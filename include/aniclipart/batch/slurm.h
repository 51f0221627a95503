// A batch as a Slurm job array: one array task per shard, each running `aniclipart batch` on its shard
// (SLURM_ARRAY_TASK_ID / SLURM_ARRAY_TASK_COUNT), one GPU per task through GRES, requeued when preempted or
// out of time (the task checkpoints on the warning signal and asks Slurm to requeue it). docs/batch.md.
#pragma once

#include <string>
#include <vector>

namespace aniclipart::batch {

struct SlurmOptions {
  std::string job_name = "aniclipart-batch";
  std::string partition;            ///< empty: the cluster's default
  int gpus_per_task = 1;            ///< GRES gpu:N per task; 0: CPU only (no --gres line)
  int cpus_per_task = 0;            ///< 0: not set
  std::string time = "01:00:00";    ///< per task
  int tasks = 0;                    ///< array size (shards); 0: one per item
  int max_parallel = 0;             ///< %M: at most M tasks at once; 0: no limit
  int signal_seconds = 120;         ///< TERM this long before the time limit (the task checkpoints)
  std::string log_dir;              ///< where %A_%a.out go (default: <out>/slurm)
  std::vector<std::string> command;  ///< the batch command each task runs (argv, absolute paths)
};

/// The sbatch script for `items` items: #SBATCH --array=0-(T-1)[%M], --requeue, --signal=B:TERM@S, --gres,
/// --time, --partition, --output; then `exec` of the command (so the batch process itself gets the signal).
std::string sbatch_script(const SlurmOptions& options, int items);

/// Submits `script_path` with `sbatch --parsable` and returns the job id. Throws Error(BadInput) with
/// sbatch's own message when it fails (no sbatch on PATH, no cluster, a bad option).
std::string submit_sbatch(const std::string& script_path);

/// Asks Slurm to requeue this task after a checkpoint (`scontrol requeue ARRAYID_TASKID`, or SLURM_JOB_ID outside
/// an array), ignoring the TERM Slurm sends back; false when not running under Slurm or scontrol refused.
bool request_requeue();

/// Quotes one argument for a POSIX shell.
std::string shell_quote(const std::string& arg);

}  // namespace aniclipart::batch
