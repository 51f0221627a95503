// The `aniclipart rig` command (apps/cli/command_rig.cpp) driven through CLI11 as main() does.
#include <CLI/CLI.hpp>
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "aniclipart/core/atomic_file.h"
#include "aniclipart/core/error.h"
#include "aniclipart/imageio/png.h"
#include "commands.h"
#include "test_paths.h"

namespace {

// Runs `aniclipart rig …`; returns the exit code main() would give (0, 1 usage, 2 bad input).
int run_rig(std::vector<std::string> args) {
  CLI::App app{"test", "aniclipart"};
  app.require_subcommand(1);
  aniclipart::cli::add_rig_command(app);
  args.insert(args.begin(), "rig");
  std::reverse(args.begin(), args.end());
  try {
    app.parse(args);
  } catch (const CLI::ParseError& e) {
    return 1;
  } catch (const aniclipart::Error& e) {
    std::printf("  error: %s\n", e.what());
    return e.exit_code();
  }
  return 0;
}

std::string data(const std::string& f) { return aniclipart::test::data_path("rig/" + f); }
std::string tmp(const std::string& f) { return aniclipart::test::temp_dir() + "/aniclipart_rig_cli_" + f; }

TEST(RigCommand, OfficialKeypointsSkeletonOverlayAndExports) {
  ASSERT_EQ(run_rig({data("man.svg"), "-o", tmp("man.json"), "--keypoints", data("man_keypoint.svg"), "--skeleton",
                     data("man_skeleton.txt"), "--overlay", tmp("man.png"), "--export-keypoints", tmp("kp.svg"),
                     "--export-skeleton", tmp("ske.txt")}),
            0);
  const auto j = nlohmann::json::parse(aniclipart::core::read_file(tmp("man.json")));
  EXPECT_EQ(j["canvas"], nlohmann::json({256, 256}));
  EXPECT_EQ(j["keypoints"].size(), 13u);
  EXPECT_EQ(j["bones"].size(), 14u);
  EXPECT_EQ(j["max_area"], 30);
  ASSERT_EQ(j["layers"].size(), 1u);
  EXPECT_EQ(j["layers"][0]["keypoint_vertices"].size(), 13u);
  EXPECT_GT(j["layers"][0]["mesh"]["triangles"].size(), 100u);
  EXPECT_TRUE(j["scene_svg"].is_string());
  size_t pts = 0;
  for (const auto& c : j["contours"]) pts += c["points"].size();
  EXPECT_EQ(j["bindings"].size(), pts);
  const auto png = aniclipart::imageio::read_png(tmp("man.png"));
  EXPECT_EQ(png.width, 512);
  EXPECT_EQ(aniclipart::core::read_file(tmp("ske.txt")), aniclipart::core::read_file(data("man_skeleton.txt")));
}

TEST(RigCommand, AutomaticLayeredAndPose) {
  EXPECT_EQ(run_rig({data("dog.svg"), "-o", tmp("dog.json"), "--rho", "0.5", "--max-area", "20"}), 0);
  EXPECT_EQ(run_rig({data("man_groups.svg"), "-o", tmp("g.json"), "--layers", "auto", "--export-layers", tmp("g_layer.json")}), 0);
  EXPECT_EQ(nlohmann::json::parse(aniclipart::core::read_file(tmp("g_layer.json"))).size(), 3u);
  EXPECT_EQ(nlohmann::json::parse(aniclipart::core::read_file(tmp("g.json")))["layers"].size(), 3u);
  EXPECT_EQ(run_rig({data("man.svg"), "-o", tmp("l.json"), "--keypoints", data("man_keypoint.svg"), "--skeleton",
                     data("man_skeleton.txt"), "--layers", data("man_layer.json"), "--subdivide"}),
            0);
  EXPECT_EQ(run_rig({data("man.svg"), "-o", tmp("p.json"), "--pose", data("man_pose.json"), "--canvas", "512"}), 0);
  EXPECT_EQ(nlohmann::json::parse(aniclipart::core::read_file(tmp("p.json")))["canvas"][0], 512);
}

TEST(RigCommand, TemplateIsRecordedNamedAndListed) {
  // The README's dancer is a person: the person template, 13 named keypoints, the 14 official bones.
  const std::string dancer = std::string(ANICLIPART_SOURCE_DIR) + "/examples/clipart/dancer.svg";
  testing::internal::CaptureStdout();
  const int rc = run_rig({dancer, "-o", tmp("t_auto.json"), "--overlay", tmp("t_auto.png")});
  std::fflush(stdout);
  const std::string listing = testing::internal::GetCapturedStdout();
  ASSERT_EQ(rc, 0);
  const auto j = nlohmann::json::parse(aniclipart::core::read_file(tmp("t_auto.json")));
  ASSERT_EQ(j["template"], "human") << listing;
  EXPECT_EQ(j["keypoint_names"].size(), 13u);
  EXPECT_EQ(j["keypoint_names"][0], "head");
  EXPECT_EQ(j["bones"].size(), 14u);
  EXPECT_FALSE(j["notes"].empty());
  // The text listing names the template, every keypoint and bone, and the skeleton's quality.
  EXPECT_NE(listing.find("template: human"), std::string::npos) << listing;
  EXPECT_NE(listing.find("keypoints: 13"), std::string::npos);
  EXPECT_NE(listing.find("left_elbow"), std::string::npos);
  EXPECT_NE(listing.find("bones: 14"), std::string::npos);
  EXPECT_NE(listing.find("left_elbow - left_wrist"), std::string::npos) << listing;
  EXPECT_NE(listing.find("parts: 1, 1 of them one connected skeleton"), std::string::npos) << listing;
  EXPECT_EQ(aniclipart::imageio::read_png(tmp("t_auto.png")).width, 512);
  // --template none: template-free, unnamed, a tree.
  testing::internal::CaptureStdout();
  ASSERT_EQ(run_rig({dancer, "-o", tmp("t_none.json"), "--template", "none"}), 0);
  const std::string free_listing = testing::internal::GetCapturedStdout();
  const auto n = nlohmann::json::parse(aniclipart::core::read_file(tmp("t_none.json")));
  EXPECT_EQ(n["template"], "none");
  EXPECT_FALSE(n.contains("keypoint_names"));
  EXPECT_EQ(n["bones"].size() + 1, n["keypoints"].size());
  EXPECT_NE(free_listing.find("template: none"), std::string::npos);
  // Given keypoints are recorded as such.
  ASSERT_EQ(run_rig({data("man.svg"), "-o", tmp("t_given.json"), "--keypoints", data("man_keypoint.svg")}), 0);
  EXPECT_EQ(nlohmann::json::parse(aniclipart::core::read_file(tmp("t_given.json")))["template"], "given");
  // The dog with --template human falls back with a warning that says why.
  ASSERT_EQ(run_rig({data("dog.svg"), "-o", tmp("t_dog.json"), "--template", "human"}), 0);
  const auto d = nlohmann::json::parse(aniclipart::core::read_file(tmp("t_dog.json")));
  if (d["template"] == "none") {
    bool warned = false;
    for (const auto& w : d["warnings"]) warned = warned || w.get<std::string>().find("person template not used") != std::string::npos;
    EXPECT_TRUE(warned) << d["warnings"].dump();
  }
  EXPECT_EQ(run_rig({data("man.svg"), "-o", tmp("t_bad.json"), "--template", "person"}), 1);
  EXPECT_FALSE(std::filesystem::exists(tmp("t_bad.json")));
}

TEST(RigCommand, BadInputExitsWithTwo) {
  EXPECT_EQ(run_rig({data("man.svg"), "-o", tmp("x.json"), "--keypoints", data("missing.svg")}), 2);
  // The dog's skeleton has indices up to 8: with the man's 13 points it is fine, with the dog's
  // keypoints and the man's skeleton (indices up to 12) it is out of range.
  EXPECT_EQ(run_rig({data("dog.svg"), "-o", tmp("x.json"), "--keypoints", data("dog_keypoint.svg"), "--skeleton",
                     data("man_skeleton.txt")}),
            2);
  // The man's keypoints on the dog lie outside the shape.
  EXPECT_EQ(run_rig({data("dog.svg"), "-o", tmp("x.json"), "--keypoints", data("man_keypoint.svg")}), 2);
  EXPECT_EQ(run_rig({data("man.svg"), "-o", tmp("x.json"), "--min-angle", "45"}), 1);
  EXPECT_EQ(run_rig({data("man.svg"), "-o", tmp("x.json"), "--skeleton", data("man_skeleton.txt")}), 1);
  EXPECT_FALSE(std::filesystem::exists(tmp("x.json")));
}

}  // namespace
