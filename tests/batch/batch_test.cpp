// The batch module: job files, sharding, item locks, status files, the Slurm script.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>

#include "aniclipart/batch/batch.h"
#include "aniclipart/batch/job_file.h"
#include "aniclipart/batch/slurm.h"
#include "aniclipart/core/error.h"
#include "test_paths.h"

namespace fs = std::filesystem;
namespace b = aniclipart::batch;
using nlohmann::json;

namespace {

fs::path scratch(const std::string& name) {
  const fs::path d = fs::path(aniclipart::test::temp_dir()) / ("batch_test_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  std::ofstream(d / "a.svg") << "<svg xmlns='http://www.w3.org/2000/svg' width='8' height='8'><rect width='8' height='8'/></svg>";
  std::ofstream(d / "b.svg") << "<svg xmlns='http://www.w3.org/2000/svg' width='8' height='8'><rect width='4' height='8'/></svg>";
  return d;
}

std::string write(const fs::path& p, const std::string& text) {
  std::ofstream(p) << text;
  return p.string();
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const aniclipart::Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(job_file, jsonl_items_defaults_and_option_arguments) {
  const fs::path d = scratch("jsonl");
  const std::string jobs = write(d / "jobs.jsonl",
                                 "{\"id\": \"one\", \"input\": \"a.svg\", \"prompt\": \"a wave\", \"frames\": 12, \"no-skeleton\": true}\n"
                                 "\n# comment\n"
                                 "{\"id\": \"two\", \"input\": \"" + (d / "b.svg").string() + "\", \"prompt\": \"p\", "
                                 "\"formats\": [\"gif\", \"lottie\"], \"steps\": 7, \"no-mlp\": false}\n");
  const auto items = b::read_job_file(jobs, json{{"steps", 50}, {"seed", 3}}, nullptr);
  ASSERT_EQ(items.size(), 2u);
  EXPECT_EQ(items[0].id, "one");
  EXPECT_EQ(items[0].input, (d / "a.svg").string());  // relative to the job file
  EXPECT_EQ(items[0].line, 1);
  EXPECT_EQ(items[1].line, 4);
  EXPECT_EQ(items[0].args, (std::vector<std::string>{"--frames", "12", "--no-skeleton", "--seed", "3", "--steps", "50"}));
  EXPECT_EQ(items[1].args, (std::vector<std::string>{"--formats", "gif,lottie", "--seed", "3", "--steps", "7"}));
}

TEST(job_file, csv_with_quotes) {
  const fs::path d = scratch("csv");
  const std::string jobs = write(d / "jobs.csv",
                                 "id,input,prompt,frames,augment\n"
                                 "x,a.svg,\"a cat, waving \"\"hello\"\"\",16,\n"
                                 "y,b.svg,\"two\nlines\",,true\n");
  const auto items = b::read_job_file(jobs, json::object(), nullptr);
  ASSERT_EQ(items.size(), 2u);
  EXPECT_EQ(items[0].prompt, "a cat, waving \"hello\"");
  EXPECT_EQ(items[0].args, (std::vector<std::string>{"--frames", "16"}));
  EXPECT_EQ(items[1].prompt, "two\nlines");
  EXPECT_EQ(items[1].args, (std::vector<std::string>{"--augment"}));
  EXPECT_EQ(items[1].line, 3);
}

TEST(job_file, every_bad_line_in_one_error) {
  const fs::path d = scratch("bad");
  const std::string jobs = write(d / "jobs.jsonl",
                                 "{\"id\": \"a\", \"input\": \"missing.svg\", \"prompt\": \"x\"}\n"
                                 "{\"id\": \"a\", \"input\": \"a.svg\", \"prompt\": \"x\"}\n"
                                 "{\"id\": \"../up\", \"input\": \"a.svg\", \"prompt\": \"x\"}\n"
                                 "[1, 2]\n"
                                 "{\"id\": \"c\", \"input\": \"a.svg\"}\n"
                                 "{\"id\": \"d\", \"input\": \"a.svg\", \"prompt\": \"x\", \"frames\": {\"n\": 1}}\n"
                                 "{\"id\": \"e\", \"input\": \"a.svg\", \"prompt\": \"x\", \"output\": \"elsewhere\"}\n"
                                 "{\"id\": \"f\", \"input\": \"a.svg\", \"prompt\": \"x\", \"bogus\": 1}\n");
  const std::string e = error_of([&] {
    b::read_job_file(jobs, json::object(), [](const b::JobItem& it) {
      for (const auto& a : it.args)
        if (a == "--bogus") return std::string("unknown option bogus");
      return std::string();
    });
  });
  EXPECT_NE(e.find(jobs), std::string::npos) << e;
  for (const std::string want : {"line 1: input", "missing.svg does not exist", "line 2: duplicate id \"a\"", "line 3: \"id\"",
                                 "line 4: not a JSON object", "line 5: \"prompt\" is missing", "line 6: frames",
                                 "line 7: \"output\" is set by the batch", "line 8: unknown option bogus"})
    EXPECT_NE(e.find(want), std::string::npos) << want << "\n" << e;
  EXPECT_NE(error_of([&] { b::read_job_file(write(d / "empty.jsonl", "\n# nothing\n"), json::object(), nullptr); })
                .find("no items"),
            std::string::npos);
  EXPECT_NE(error_of([&] { b::read_job_file(jobs, json{{"id", "x"}}, nullptr); }).find("cannot have a default"),
            std::string::npos);
  EXPECT_NE(error_of([&] { b::read_job_file((d / "none.jsonl").string(), json::object(), nullptr); }).find("cannot open"),
            std::string::npos);
  EXPECT_NE(error_of([&] { b::read_job_file(write(d / "x.csv", "id,input,prompt\nq,a.svg\n"), json::object(), nullptr); })
                .find("line 2: 2 fields, the header has 3"),
            std::string::npos);
}

TEST(shard, every_item_exactly_once_for_one_to_seven_shards) {
  for (int n = 1; n <= 7; ++n)
    for (size_t items : {0u, 1u, 5u, 13u}) {
      std::multiset<size_t> seen;
      for (int k = 0; k < n; ++k)
        for (size_t i : b::shard_items(items, {k, n})) {
          EXPECT_EQ(static_cast<int>(i % n), k);
          seen.insert(i);
        }
      ASSERT_EQ(seen.size(), items) << n;
      for (size_t i = 0; i < items; ++i) EXPECT_EQ(seen.count(i), 1u) << "item " << i << " with " << n << " shards";
    }
  EXPECT_EQ(b::parse_shard("2/5").index, 2);
  EXPECT_EQ(b::parse_shard("2/5").count, 5);
  for (const char* bad : {"5/5", "-1/3", "1", "a/b", "1/0", "1/2x"}) EXPECT_THROW(b::parse_shard(bad), aniclipart::Error) << bad;
}

TEST(shard, from_the_slurm_array_environment) {
  setenv("SLURM_ARRAY_TASK_ID", "7", 1);
  setenv("SLURM_ARRAY_TASK_COUNT", "4", 1);
  setenv("SLURM_ARRAY_TASK_MIN", "5", 1);
  const b::Shard s = b::shard_from_environment({0, 0});
  EXPECT_EQ(s.index, 2);
  EXPECT_EQ(s.count, 4);
  EXPECT_EQ(b::shard_from_environment({1, 3}).index, 1);  // an explicit --shard wins
  setenv("SLURM_ARRAY_TASK_ID", "20", 1);
  EXPECT_THROW(b::shard_from_environment({0, 0}), aniclipart::Error);
  unsetenv("SLURM_ARRAY_TASK_ID");
  unsetenv("SLURM_ARRAY_TASK_COUNT");
  unsetenv("SLURM_ARRAY_TASK_MIN");
  EXPECT_EQ(b::shard_from_environment({0, 0}).count, 1);
}

TEST(item_lock, held_by_a_live_process_then_taken_over_from_a_killed_one) {
  const fs::path d = scratch("lock") / "item";
  int pipefd[2];
  ASSERT_EQ(pipe(pipefd), 0);
  const pid_t child = fork();
  if (child == 0) {
    b::ItemLock l;
    const char ok = l.acquire(d.string(), 900) ? 'y' : 'n';
    (void)!write(pipefd[1], &ok, 1);
    pause();  // hold it until killed
    _exit(0);
  }
  char got = 0;
  ASSERT_EQ(read(pipefd[0], &got, 1), 1);
  ASSERT_EQ(got, 'y');
  b::ItemLock mine;
  EXPECT_FALSE(mine.acquire(d.string(), 900));  // the child is alive
  kill(child, SIGKILL);
  waitpid(child, nullptr, 0);
  EXPECT_TRUE(mine.acquire(d.string(), 900));  // its lock is stale now
  EXPECT_TRUE(mine.held());
  mine.release();
  EXPECT_FALSE(fs::exists(d / "lock"));
  // Another host's lock is taken over only once its heartbeat is old.
  std::ofstream(d / "lock") << "some-other-host 12345 0\n";
  b::ItemLock other;
  EXPECT_FALSE(other.acquire(d.string(), 900));
  const auto old = fs::file_time_type::clock::now() - std::chrono::hours(1);
  fs::last_write_time(d / "lock", old);
  EXPECT_TRUE(other.acquire(d.string(), 900));
}

TEST(status, round_trip_and_summary) {
  const fs::path d = scratch("status");
  b::ItemStatus s;
  s.id = "x";
  s.state = "failed";
  s.error = "boom";
  s.steps_done = 3;
  s.steps = 10;
  s.seconds = 7200;
  s.device = "cuda";
  s.attempts = 2;
  fs::create_directories(d / "x");
  std::ofstream(d / "x" / "status.json") << b::status_to_json(s).dump();
  const b::ItemStatus r = b::read_status((d / "x").string());
  EXPECT_EQ(r.error, "boom");
  EXPECT_EQ(r.attempts, 2);
  std::ofstream(d / "batch.json") << json{{"format", "aniclipart-batch"}, {"items", json::array({"x", "y"})}}.dump();
  const b::BatchSummary sum = b::summarize(d.string());
  ASSERT_EQ(sum.items.size(), 2u);
  EXPECT_EQ(sum.failed, 1);
  EXPECT_EQ(sum.left, 1);
  EXPECT_NEAR(sum.gpu_hours, 2.0, 1e-9);
  std::ofstream(d / "x" / "status.json") << "{broken";
  EXPECT_THROW(b::read_status((d / "x").string()), aniclipart::Error);
}

TEST(slurm, the_script_names_array_gres_requeue_and_signal) {
  b::SlurmOptions o;
  o.partition = "gpu";
  o.max_parallel = 3;
  o.time = "02:00:00";
  o.log_dir = "/runs/slurm";
  o.command = {"/usr/bin/aniclipart", "batch", "/data/jobs one.jsonl", "-o", "/runs"};
  const std::string s = b::sbatch_script(o, 10);
  for (const std::string want : {"#!/bin/bash\n", "#SBATCH --array=0-9%3\n", "#SBATCH --partition=gpu\n",
                                 "#SBATCH --gres=gpu:1\n", "#SBATCH --time=02:00:00\n", "#SBATCH --requeue\n",
                                 "#SBATCH --signal=B:TERM@120\n", "#SBATCH --output=/runs/slurm/%A_%a.out\n",
                                 "exec /usr/bin/aniclipart batch '/data/jobs one.jsonl' -o /runs\n"})
    EXPECT_NE(s.find(want), std::string::npos) << want << "\n" << s;
  o.gpus_per_task = 0;
  o.tasks = 4;
  o.max_parallel = 0;
  const std::string cpu = b::sbatch_script(o, 10);
  EXPECT_EQ(cpu.find("--gres"), std::string::npos);
  EXPECT_NE(cpu.find("#SBATCH --array=0-3\n"), std::string::npos);
  EXPECT_EQ(b::shell_quote("it's"), "'it'\\''s'");
  EXPECT_THROW(b::sbatch_script(o, 0), aniclipart::Error);
}
