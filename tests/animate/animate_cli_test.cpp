// The `aniclipart animate` command: exit codes, the missing-model message, --resume rules, a short run.
#include <ATen/Context.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "animate/animate_fixtures.h"

namespace fs = std::filesystem;

namespace {

struct Result {
  int code = -1;
  std::string err;
};

Result run_cli(const std::string& args, const std::string& name) {
  const fs::path dir = fs::path(aniclipart::test::temp_dir()) / ("animate_cli_" + name);
  fs::create_directories(dir);
  const std::string err_file = (dir / "stderr.txt").string();
  const std::string cmd = std::string(ANICLIPART_CLI) + " animate " + args + " 2> " + err_file;
  const int status = std::system(cmd.c_str());
  Result r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(err_file);
  std::stringstream ss;
  ss << in.rdbuf();
  r.err = ss.str();
  return r;
}

std::string out_dir(const std::string& name) {
  const fs::path d = fs::path(aniclipart::test::temp_dir()) / ("animate_cli_run_" + name);
  fs::remove_all(d);
  return d.string();
}

std::string tiny() { return aniclipart::test::shared_path("fixtures/tiny-t2v"); }

std::string dog_args() {
  using namespace aniclipart::animate::test;
  return dog_svg() + " --prompt 'a dog' --keypoints " + dog_keypoints() + " --skeleton " + dog_skeleton() +
         " --max-area 120 --frames 4 --loop-count 1 --render-size 64 --inter-dim 16 --quiet";
}

}  // namespace

TEST(animate_cli, missingModelIsOneClearErrorWithExitCode2) {
  const std::string missing = out_dir("no_model_here");
  const Result r = run_cli(dog_args() + " --model " + missing + " -o " + out_dir("missing"), "missing");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("ali-vilab/text-to-video-ms-1.7b"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("CC-BY-NC-4.0"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(missing), std::string::npos) << r.err;
  // One message: a single "error:" line prefix.
  EXPECT_EQ(r.err.find("error:"), r.err.rfind("error:")) << r.err;
  EXPECT_FALSE(fs::exists(fs::path(out_dir("missing")) / "config.json"));
}

TEST(animate_cli, usageErrors) {
  EXPECT_EQ(run_cli("--resume " + out_dir("x") + " --frames 8", "resume_extra").code, 1);
  EXPECT_EQ(run_cli(dog_args() + " --model " + tiny() + " --deformation mls -o " + out_dir("bad"), "bad_def").code, 1);
  EXPECT_EQ(run_cli("--prompt x", "no_input").code, 1);
  EXPECT_EQ(run_cli("--resume " + out_dir("nothing"), "resume_nothing").code, 2);
}

TEST(animate_cli, cudaWithoutCudaIsOneClearUsageErrorAndWritesNothing) {
  if (at::hasCUDA()) GTEST_SKIP() << "this machine has CUDA";
  const std::string out = out_dir("no_cuda");
  const Result r = run_cli(dog_args() + " --model " + tiny() + " --device cuda -o " + out, "no_cuda");
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("--device cuda"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--device cpu"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("frame #"), std::string::npos) << "a LibTorch backtrace leaked: " << r.err;
  EXPECT_FALSE(fs::exists(out)) << "nothing may be written";
}

TEST(animate_cli, stopAfterThenResumeCompletesTheRun) {
  const std::string out = out_dir("short");
  const std::string common = dog_args() + " --model " + tiny() + " --steps 2 --formats gif -o " + out;
  const Result a = run_cli(common + " --stop-after 1", "short_a");
  ASSERT_EQ(a.code, 0) << a.err;
  EXPECT_TRUE(fs::exists(fs::path(out) / "checkpoint.safetensors"));
  EXPECT_FALSE(fs::exists(fs::path(out) / "animation.gif"));
  const Result b = run_cli("--resume " + out + " --quiet", "short_b");
  ASSERT_EQ(b.code, 0) << b.err;
  EXPECT_TRUE(fs::exists(fs::path(out) / "animation.gif"));
  EXPECT_TRUE(fs::exists(fs::path(out) / "anim.json"));
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(animate_cli, imageSdsRunsWithTinySdAndResumesBitIdentically) {
  const std::string sd = aniclipart::test::shared_path("fixtures/tiny-sd");
  const std::string base = dog_args() + " --loss image-sds --image-model " + sd +
                           " --image-sds-size 64 --formats gif --checkpoint-every 0";
  const std::string common = base + " --steps 2";
  const std::string whole = out_dir("image_sds_whole"), split = out_dir("image_sds_split");
  const Result w = run_cli(common + " -o " + whole, "image_sds_whole");
  ASSERT_EQ(w.code, 0) << w.err;
  EXPECT_TRUE(fs::exists(fs::path(whole) / "animation.gif"));
  // The loss's own defaults went into config.json: s = 100, t in [20, 980].
  const std::string config = read_text(fs::path(whole) / "config.json");
  EXPECT_NE(config.find("\"loss\": \"image-sds\""), std::string::npos) << config;
  EXPECT_NE(config.find("\"guidance_scale\": 100"), std::string::npos) << config;
  EXPECT_NE(config.find("\"t_min\": 20"), std::string::npos) << config;
  EXPECT_NE(config.find("\"t_max\": 980"), std::string::npos) << config;
  const Result a = run_cli(common + " -o " + split + " --stop-after 1", "image_sds_a");
  ASSERT_EQ(a.code, 0) << a.err;
  EXPECT_FALSE(fs::exists(fs::path(split) / "animation.gif"));
  const Result b = run_cli("--resume " + split + " --quiet", "image_sds_b");
  ASSERT_EQ(b.code, 0) << b.err;
  EXPECT_EQ(read_text(fs::path(split) / "anim.json"), read_text(fs::path(whole) / "anim.json"));
  // An explicit --guidance wins over the image-SDS default.
  const std::string own = out_dir("image_sds_own");
  ASSERT_EQ(run_cli(base + " --steps 0 --guidance 7.5 -o " + own, "image_sds_own").code, 0);
  EXPECT_NE(read_text(fs::path(own) / "config.json").find("\"guidance_scale\": 7.5"), std::string::npos);
}

TEST(animate_cli, imageSdsWithoutItsModelIsOneClearErrorAndWritesNothing) {
  const std::string missing = out_dir("no_sd_here");
  const std::string out = out_dir("image_sds_missing");
  const Result r = run_cli(dog_args() + " --loss image-sds --image-model " + missing + " -o " + out, "image_sds_missing");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("stable-diffusion-v1-5/stable-diffusion-v1-5"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("CreativeML OpenRAIL-M"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(missing), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("error:"), r.err.rfind("error:")) << r.err;
  EXPECT_FALSE(fs::exists(fs::path(out) / "config.json"));
  // A text-to-video folder has every file but the wrong UNet: refused by name, before anything is written.
  const Result v = run_cli(dog_args() + " --loss image-sds --image-model " + tiny() + " -o " + out, "image_sds_t2v");
  EXPECT_EQ(v.code, 2) << v.err;
  EXPECT_NE(v.err.find("UNet3DConditionModel"), std::string::npos) << v.err;
  EXPECT_FALSE(fs::exists(fs::path(out) / "config.json"));
  // The variable is read when --image-model is absent.
  const std::string cmd_env = "ANICLIPART_IMAGE_MODEL=" + missing + " ";
  const std::string err_file = out_dir("image_sds_env_err") + ".txt";
  const int status = std::system((cmd_env + ANICLIPART_CLI + " animate " + dog_args() + " --loss image-sds -o " + out +
                                  " 2> " + err_file).c_str());
  EXPECT_EQ(WEXITSTATUS(status), 2);
  const std::string env_err = read_text(err_file);
  EXPECT_NE(env_err.find(missing), std::string::npos) << env_err;
  EXPECT_NE(env_err.find("ANICLIPART_IMAGE_MODEL"), std::string::npos) << env_err;
}
