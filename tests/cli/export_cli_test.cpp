// `aniclipart pose --anim`, `aniclipart export` and `aniclipart eval motion`: an animation made from
// given keypoints, exported to every format, errors naming the file, nothing left behind on failure.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "support/cli_runner.h"
#include "sway_animation.h"

namespace fs = std::filesystem;
using aniclipart::test::CliRun;

namespace {

CliRun run(const std::string& args) { return aniclipart::test::run_cli(ANICLIPART_CLI, args); }

// The dancer swaying over 6 frames at 12 fps (sway_animation.h): d/sway/anim.json.
fs::path make_animation(const fs::path& d) { return aniclipart::test::make_sway_animation(d, "sway", 0.05, "--fps 12"); }

TEST(export_cli, pose_makes_an_animation_file_from_keypoints) {
  const fs::path d = aniclipart::test::scratch_dir("export_cli");
  const fs::path anim = make_animation(d);
  const nlohmann::json j = nlohmann::json::parse(aniclipart::test::slurp(anim));
  EXPECT_EQ(j["format"], "aniclipart-animation");
  EXPECT_EQ(j["frames"], 6);
  EXPECT_EQ(j["fps"], 12);
  EXPECT_EQ(j["trajectories"]["kind"], "frames");
  EXPECT_EQ(j["trajectories"]["frames"].size(), 6u);
}

TEST(export_cli, writes_every_format_by_extension) {
  const fs::path d = aniclipart::test::scratch_dir("export_cli");
  const fs::path anim = make_animation(d);
  for (const std::string name : {"a.gif", "a.mp4", "a.webp", "a.svg", "a.json", "a.lottie", "a.html"}) {
    const CliRun r = run("export " + anim.string() + " -o " + (d / name).string() + " --size 64");
    ASSERT_EQ(r.code, 0) << name << ": " << r.err;
    EXPECT_GT(fs::file_size(d / name), 100u) << name;
  }
  CliRun r = run("export " + anim.string() + " -o " + (d / "seq.png").string() + " --size 32");
  ASSERT_EQ(r.code, 0) << r.err;
  for (int f = 0; f < 6; ++f) EXPECT_TRUE(fs::exists(d / ("seq_000" + std::to_string(f) + ".png"))) << f;
  r = run("export " + anim.string() + " -o " + (d / "sheet.png").string() + " --format sprite --size 32");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(d / "sheet.png"));
  const nlohmann::json lottie = nlohmann::json::parse(aniclipart::test::slurp(d / "a.json"));
  EXPECT_EQ(lottie["fr"], 12);
  EXPECT_EQ(lottie["op"].get<double>() - lottie["ip"].get<double>(), 6);
  const std::string svg = aniclipart::test::slurp(d / "a.svg");
  EXPECT_NE(svg.find("<animate"), std::string::npos);
  EXPECT_NE(svg.find("repeatCount=\"indefinite\""), std::string::npos);
}

TEST(export_cli, bad_inputs_name_the_file_and_leave_nothing) {
  const fs::path d = aniclipart::test::scratch_dir("export_cli");
  const fs::path anim = make_animation(d);
  CliRun r = run("export " + anim.string() + " -o " + (d / "a.xyz").string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("a.xyz"), std::string::npos) << r.err;
  std::ofstream(d / "broken.json") << "{\"format\": \"aniclipart-animation\", \"version\": 1}";
  r = run("export " + (d / "broken.json").string() + " -o " + (d / "b.gif").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("broken.json"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d / "b.gif"));
  r = run("export " + anim.string() + " -o " + (d / "no_such_dir" / "c.gif").string());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("c.gif"), std::string::npos) << r.err;
  r = run("export " + (d / "missing.json").string() + " -o " + (d / "c.gif").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("missing.json"), std::string::npos) << r.err;
  for (const auto& e : fs::directory_iterator(d))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
}

TEST(export_cli, runs_without_libtorch_or_the_full_binary) {
  const fs::path d = aniclipart::test::scratch_dir("export_cli");
  const fs::path anim = make_animation(d);
  // With the LibTorch binary out of reach, export still works: it never hands over to it.
  const CliRun r = aniclipart::test::run_cli("ANICLIPART_FULL=/nonexistent/aniclipart-full " + std::string(ANICLIPART_CLI),
                                             "export " + anim.string() + " -o " + (d / "x.gif").string() + " --size 48");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_GT(fs::file_size(d / "x.gif"), 100u);
  // The binary that runs it links neither LibTorch nor FFmpeg (the MP4 encoder is a plugin opened
  // on first use) but does link the GIF and WebP encoders.
  const fs::path exporter = fs::path(ANICLIPART_CLI).parent_path() / "aniclipart-export";
  const CliRun ldd = aniclipart::test::run_cli("ldd", exporter.string());
  ASSERT_EQ(ldd.code, 0) << ldd.err;
  EXPECT_NE(ldd.out.find("libgif"), std::string::npos) << ldd.out;
  EXPECT_NE(ldd.out.find("libwebp"), std::string::npos) << ldd.out;
  for (const char* lib : {"libtorch", "libc10", "libavcodec", "libavformat"})
    EXPECT_EQ(ldd.out.find(lib), std::string::npos) << lib << " in\n" << ldd.out;
  // MP4 loads the plugin; a plugin that cannot be loaded is a clear error and leaves no file.
  CliRun mp4 = run("export " + anim.string() + " -o " + (d / "x.mp4").string() + " --size 48");
  ASSERT_EQ(mp4.code, 0) << mp4.err;
  EXPECT_GT(fs::file_size(d / "x.mp4"), 100u);
  mp4 = aniclipart::test::run_cli("ANICLIPART_MP4_PLUGIN=/nonexistent/libaniclipart_mp4.so " + exporter.string(),
                                  "export " + anim.string() + " -o " + (d / "y.mp4").string());
  EXPECT_EQ(mp4.code, 3) << mp4.err;  // an internal error: the installation is incomplete
  EXPECT_NE(mp4.err.find("/nonexistent/libaniclipart_mp4.so"), std::string::npos) << mp4.err;
  EXPECT_FALSE(fs::exists(d / "y.mp4"));
  for (const auto& e : fs::directory_iterator(d))
    EXPECT_EQ(e.path().filename().string().find("y.mp4"), std::string::npos) << e.path();
}

TEST(export_cli, eval_motion_reports_the_three_metrics) {
  const fs::path d = aniclipart::test::scratch_dir("export_cli");
  const fs::path anim = make_animation(d);
  CliRun r = run("eval motion " + anim.string() + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_GT(j["motion_vibrancy"].get<double>(), 0);
  EXPECT_GT(j["temporal_consistency"].get<double>(), 0);
  EXPECT_GE(j["geometric_deviation"].get<double>(), 0);
  EXPECT_EQ(j["frames"], 6);
  // A folder of runs gives one table row per anim.json.
  r = run("eval motion " + d.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("anim.json"), std::string::npos) << r.out;
  r = run("eval motion " + (d / "rig.json").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("rig.json"), std::string::npos) << r.err;
}

}  // namespace
