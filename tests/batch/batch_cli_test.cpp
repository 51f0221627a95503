// `aniclipart batch` end to end with the tiny model: runs, skips what is done, survives a bad item,
// checkpoints on SIGTERM and resumes to the same result as an uninterrupted run, shards, and `batch status`.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "aniclipart/core/atomic_file.h"
#include "test_paths.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

struct CliRun {
  int code = -1;
  std::string out;
};

CliRun run(const std::string& args) {
  const fs::path log = fs::path(aniclipart::test::temp_dir()) / ("batch_cli_" + std::to_string(::getpid()) + ".log");
  const std::string cmd = std::string(ANICLIPART_CLI) + " " + args + " > " + log.string() + " 2>&1";
  const int st = std::system(cmd.c_str());
  CliRun r;
  r.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  r.out = aniclipart::core::read_file(log.string());
  return r;
}

fs::path scratch(const std::string& name) {
  const fs::path d = fs::path(aniclipart::test::temp_dir()) / ("batch_cli_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  fs::copy_file(std::string(ANICLIPART_SOURCE_DIR) + "/examples/clipart/dancer.svg", d / "dancer.svg");
  fs::copy_file(aniclipart::test::data_path("rig/dog.svg"), d / "dog.svg");
  std::ofstream(d / "blank.svg") << "<svg xmlns='http://www.w3.org/2000/svg' width='10' height='10'/>";
  return d;
}

std::string common() {
  return " --model " + aniclipart::test::shared_path("fixtures/tiny-t2v") +
         " --frames 4 --loop-count 1 --render-size 64 --inter-dim 16 --formats gif --checkpoint-every 1";
}

json status_of(const fs::path& item) {
  return json::parse(aniclipart::core::read_file((item / "status.json").string()), nullptr, false);
}

}  // namespace

TEST(batch_cli, runs_skips_done_items_and_records_a_bad_one) {
  const fs::path d = scratch("basic");
  std::ofstream(d / "jobs.jsonl") << "{\"id\": \"dancer\", \"input\": \"dancer.svg\", \"prompt\": \"a person dancing\", \"steps\": 2}\n"
                                     "{\"id\": \"blank\", \"input\": \"blank.svg\", \"prompt\": \"nothing\", \"steps\": 2}\n"
                                     "{\"id\": \"dog\", \"input\": \"dog.svg\", \"prompt\": \"a dog\", \"steps\": 2, \"template\": \"none\"}\n";
  const std::string runs = (d / "runs").string();
  const CliRun a = run("batch " + (d / "jobs.jsonl").string() + " -o " + runs + common());
  EXPECT_EQ(a.code, 2) << a.out;  // one item failed
  EXPECT_NE(a.out.find("1 item(s) failed"), std::string::npos) << a.out;
  EXPECT_EQ(status_of(d / "runs" / "dancer")["state"], "done");
  EXPECT_EQ(status_of(d / "runs" / "dog")["state"], "done");  // after the bad one: the batch went on
  const json bad = status_of(d / "runs" / "blank");
  EXPECT_EQ(bad["state"], "failed");
  EXPECT_NE(bad.value("error", "").find("blank.svg"), std::string::npos) << bad.dump();
  EXPECT_TRUE(fs::exists(d / "runs" / "dancer" / "animation.gif"));
  // Again: the done items are skipped (anim.json untouched), the failed one is retried.
  const auto stamp = fs::last_write_time(d / "runs" / "dancer" / "anim.json");
  const CliRun b = run("batch " + (d / "jobs.jsonl").string() + " -o " + runs + common());
  EXPECT_NE(b.out.find("2 already done"), std::string::npos) << b.out;
  EXPECT_EQ(fs::last_write_time(d / "runs" / "dancer" / "anim.json"), stamp);
  EXPECT_EQ(status_of(d / "runs" / "blank")["attempts"], 2);
  // The status table and its JSON.
  const CliRun t = run("batch status " + runs);
  EXPECT_EQ(t.code, 0) << t.out;
  EXPECT_NE(t.out.find("3 item(s): 2 done, 0 running, 1 failed"), std::string::npos) << t.out;
  const CliRun j = run("batch status " + runs + " --json");
  const json js = json::parse(j.out.substr(j.out.find('{')));
  EXPECT_EQ(js["done"], 2);
  EXPECT_EQ(js["items"].size(), 3u);
  // The batch as a paper table: one row per item with an animation, and the mean and median.
  const CliRun e = run("eval motion " + runs + " --json --summary");
  ASSERT_EQ(e.code, 0) << e.out;
  const json ev = json::parse(e.out.substr(e.out.find('{')));
  ASSERT_EQ(ev["count"], 2);
  const double v0 = ev["items"][0]["motion_vibrancy"], v1 = ev["items"][1]["motion_vibrancy"];
  EXPECT_NEAR(ev["mean"]["motion_vibrancy"].get<double>(), 0.5 * (v0 + v1), 1e-12);
  EXPECT_NEAR(ev["median"]["motion_vibrancy"].get<double>(), 0.5 * (v0 + v1), 1e-12);
  EXPECT_NE(run("eval motion " + runs).out.find("mean of 2"), std::string::npos);
  // A job file with problems is refused whole (exit 2) before anything runs.
  std::ofstream(d / "bad.jsonl") << "{\"id\": \"z\", \"input\": \"dog.svg\", \"prompt\": \"x\", \"framez\": 4}\n";
  const CliRun v = run("batch " + (d / "bad.jsonl").string() + " -o " + (d / "runs2").string() + common());
  EXPECT_EQ(v.code, 2);
  EXPECT_NE(v.out.find("line 1: unknown option(s) framez"), std::string::npos) << v.out;
  EXPECT_FALSE(fs::exists(d / "runs2"));
}

TEST(batch_cli, sigterm_checkpoints_and_the_rerun_resumes_to_the_uninterrupted_result) {
  const fs::path d = scratch("resume");
  std::ofstream(d / "jobs.jsonl") << "{\"id\": \"dancer\", \"input\": \"dancer.svg\", \"prompt\": \"a person dancing\", \"steps\": 12}\n";
  const std::string jobs = (d / "jobs.jsonl").string();
  // The reference: the same item without interruption.
  ASSERT_EQ(run("batch " + jobs + " -o " + (d / "whole").string() + common()).code, 0);
  // Interrupted: SIGTERM once the item is a few steps in.
  const pid_t child = fork();
  if (child == 0) {
    const std::string args = "batch " + jobs + " -o " + (d / "split").string() + common();
    execl("/bin/sh", "sh", "-c", (std::string("exec ") + ANICLIPART_CLI + " " + args + " > /dev/null 2>&1").c_str(),
          static_cast<char*>(nullptr));
    _exit(127);
  }
  const fs::path item = d / "split" / "dancer";
  for (int i = 0; i < 600; ++i) {
    if (fs::exists(item / "checkpoint.json") && fs::exists(item / "status.json") &&
        status_of(item).value("state", "") == "running")
      break;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ::kill(child, SIGTERM);
  int st = 0;
  ::waitpid(child, &st, 0);
  ASSERT_TRUE(WIFEXITED(st));
  EXPECT_NE(WEXITSTATUS(st), 0);
  const json mid = status_of(item);
  ASSERT_EQ(mid["state"], "interrupted") << mid.dump();
  EXPECT_LT(mid["steps_done"].get<int>(), 12);
  EXPECT_FALSE(fs::exists(item / "lock"));
  const CliRun again = run("batch " + jobs + " -o " + (d / "split").string() + common());
  ASSERT_EQ(again.code, 0) << again.out;
  EXPECT_NE(again.out.find("resuming"), std::string::npos) << again.out;
  EXPECT_EQ(status_of(item)["state"], "done");
  EXPECT_EQ(status_of(item)["attempts"], 2);
  EXPECT_EQ(aniclipart::core::read_file((item / "anim.json").string()),
            aniclipart::core::read_file((d / "whole" / "dancer" / "anim.json").string()));
}

TEST(batch_cli, shards_split_the_items_and_together_run_each_once) {
  const fs::path d = scratch("shards");
  std::ostringstream jobs;
  for (int i = 0; i < 5; ++i)
    jobs << "{\"id\": \"i" << i << "\", \"input\": \"dog.svg\", \"prompt\": \"a dog\", \"steps\": 1, \"template\": \"none\"}\n";
  std::ofstream(d / "jobs.jsonl") << jobs.str();
  const std::string base = "batch " + (d / "jobs.jsonl").string() + " -o " + (d / "runs").string() + common();
  ASSERT_EQ(run(base + " --shard 0/2").code, 0);
  for (int i = 0; i < 5; ++i) EXPECT_EQ(fs::exists(d / "runs" / ("i" + std::to_string(i)) / "anim.json"), i % 2 == 0) << i;
  // The Slurm array's environment picks the shard the same way.
  setenv("SLURM_ARRAY_TASK_ID", "1", 1);
  setenv("SLURM_ARRAY_TASK_COUNT", "2", 1);
  const CliRun second = run(base);
  unsetenv("SLURM_ARRAY_TASK_ID");
  unsetenv("SLURM_ARRAY_TASK_COUNT");
  ASSERT_EQ(second.code, 0) << second.out;
  for (int i = 0; i < 5; ++i) EXPECT_TRUE(fs::exists(d / "runs" / ("i" + std::to_string(i)) / "anim.json")) << i;
  for (int i = 0; i < 5; ++i) EXPECT_EQ(status_of(d / "runs" / ("i" + std::to_string(i)))["attempts"], 1) << i;
  // --slurm writes the job-array script without running anything.
  const CliRun s = run(base + " --slurm --partition debug --max-parallel 2 --gpus-per-task 0 --time 00:10:00");
  ASSERT_EQ(s.code, 0) << s.out;
  const std::string script = aniclipart::core::read_file((d / "runs" / "slurm" / "batch.sbatch").string());
  EXPECT_NE(script.find("#SBATCH --array=0-4%2"), std::string::npos) << script;
  EXPECT_NE(script.find(" batch " + (d / "jobs.jsonl").string() + " -o " + (d / "runs").string()), std::string::npos) << script;
  EXPECT_NE(script.find("--model " + aniclipart::test::shared_path("fixtures/tiny-t2v")), std::string::npos) << script;
}
