// The `aniclipart pose` command (apps/cli/command_pose.cpp) driven through CLI11 as main() does, on
// rigs made by the `aniclipart rig` command from tests/data/rig.
#include <CLI/CLI.hpp>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "aniclipart/core/atomic_file.h"
#include "aniclipart/core/error.h"
#include "aniclipart/imageio/png.h"
#include "commands.h"
#include "test_paths.h"

namespace {

using nlohmann::json;

int run(std::vector<std::string> args) {
  CLI::App app{"test", "aniclipart"};
  app.require_subcommand(1);
  aniclipart::cli::add_rig_command(app);
  aniclipart::cli::add_pose_command(app);
  std::reverse(args.begin(), args.end());
  try {
    app.parse(args);
  } catch (const CLI::ParseError&) {
    return 1;
  } catch (const aniclipart::Error& e) {
    std::printf("  error: %s\n", e.what());
    return e.exit_code();
  }
  return 0;
}

std::string data(const std::string& f) { return aniclipart::test::data_path("rig/" + f); }
std::string tmp(const std::string& f) { return aniclipart::test::temp_dir() + "/aniclipart_pose_cli_" + f; }

// Frame 0: the rest keypoints; frame q: every keypoint moved by a few pixels.
json make_poses(const json& rig, int frames) {
  json out = json::array();
  for (int q = 0; q < frames; ++q) {
    json f = json::array();
    for (size_t k = 0; k < rig["keypoints"].size(); ++k) {
      const double x = rig["keypoints"][k][0], y = rig["keypoints"][k][1];
      f.push_back({x + (q ? 4 * std::sin(q + 0.7 * k) : 0.0), y + (q ? 3 * std::cos(q + 1.3 * k) : 0.0)});
    }
    out.push_back(f);
  }
  return {{"frames", out}};
}

void write(const std::string& path, const json& j) { aniclipart::core::write_file_atomic(path, j.dump()); }

TEST(PoseCommand, ArapRestPoseReproducesMeshAndFramesRender) {
  ASSERT_EQ(run({"rig", data("man.svg"), "-o", tmp("man.json"), "--keypoints", data("man_keypoint.svg"), "--skeleton",
                 data("man_skeleton.txt")}),
            0);
  const json rig = json::parse(aniclipart::core::read_file(tmp("man.json")));
  write(tmp("poses.json"), make_poses(rig, 3));
  std::filesystem::remove_all(tmp("frames"));
  ASSERT_EQ(run({"pose", tmp("man.json"), "--poses", tmp("poses.json"), "-o", tmp("out.json"), "--frames-dir",
                 tmp("frames")}),
            0);
  const json out = json::parse(aniclipart::core::read_file(tmp("out.json")));
  ASSERT_EQ(out["layers"].size(), rig["layers"].size());
  const json& mesh = rig["layers"][0]["mesh"]["vertices"];
  const json& v = out["layers"][0]["vertices"];
  ASSERT_EQ(v.size(), 3u);
  ASSERT_EQ(v[0].size(), mesh.size());
  double rest_err = 0, moved = 0;
  for (size_t i = 0; i < mesh.size(); ++i)
    for (int c = 0; c < 2; ++c) {
      rest_err = std::max(rest_err, std::abs(v[0][i][c].get<double>() - mesh[i][c].get<double>()));
      moved = std::max(moved, std::abs(v[2][i][c].get<double>() - mesh[i][c].get<double>()));
    }
  EXPECT_LT(rest_err, 1e-6);
  EXPECT_GT(moved, 0.5);
  // Handles follow their targets (soft weight 3000: within a small fraction of a pixel).
  const json poses = make_poses(rig, 3);
  for (size_t h = 0; h < rig["layers"][0]["keypoint_vertices"].size(); ++h) {
    const int vi = rig["layers"][0]["keypoint_vertices"][h], ki = rig["layers"][0]["keypoint_indices"][h];
    EXPECT_NEAR(v[2][vi][0].get<double>(), poses["frames"][2][ki][0].get<double>(), 1e-2);
  }
  for (int f = 0; f < 3; ++f) {
    char name[32];
    std::snprintf(name, sizeof name, "/frame_%04d.png", f);
    const auto png = aniclipart::imageio::read_png(tmp("frames") + name);
    EXPECT_EQ(png.width, rig["canvas"][0].get<int>());
    size_t covered = 0;
    for (size_t i = 3; i < png.pixels.size(); i += 4) covered += png.pixels[i] > 0;
    EXPECT_GT(covered, 1000u) << "frame " << f << " is empty";
  }
}

TEST(PoseCommand, LayeredRigAndLbs) {
  ASSERT_EQ(run({"rig", data("man.svg"), "-o", tmp("layers.json"), "--keypoints", data("man_keypoint.svg"),
                 "--skeleton", data("man_skeleton.txt"), "--layers", data("man_layer.json"), "--subdivide"}),
            0);
  const json rig = json::parse(aniclipart::core::read_file(tmp("layers.json")));
  ASSERT_GT(rig["layers"].size(), 1u);
  write(tmp("lposes.json"), make_poses(rig, 2));
  ASSERT_EQ(run({"pose", tmp("layers.json"), "--poses", tmp("lposes.json"), "-o", tmp("lout.json"), "--frames-dir",
                 tmp("lframes")}),
            0);
  EXPECT_EQ(json::parse(aniclipart::core::read_file(tmp("lout.json")))["layers"].size(), rig["layers"].size());
  ASSERT_EQ(run({"pose", tmp("layers.json"), "--poses", tmp("lposes.json"), "-o", tmp("lbs.json"), "--method", "lbs"}),
            0);
  const json lbs = json::parse(aniclipart::core::read_file(tmp("lbs.json")));
  EXPECT_EQ(lbs["method"], "lbs");
  EXPECT_EQ(lbs["layers"][1]["vertices"][1].size(), rig["layers"][1]["mesh"]["vertices"].size());
}

TEST(PoseCommand, BadInputExitsWithTwoAndWritesNothing) {
  ASSERT_EQ(run({"rig", data("man.svg"), "-o", tmp("bad_rig.json"), "--keypoints", data("man_keypoint.svg")}), 0);
  const json rig = json::parse(aniclipart::core::read_file(tmp("bad_rig.json")));
  json wrong_k = make_poses(rig, 2);
  wrong_k["frames"][1].erase(0);
  write(tmp("wrong_k.json"), wrong_k);
  aniclipart::core::write_file_atomic(tmp("malformed.json"), "{\"frames\": [[[1, 2],");
  aniclipart::core::write_file_atomic(tmp("nan.json"), "{\"frames\": [[[NaN, 2]]]}");
  json not_xy = make_poses(rig, 1);
  not_xy["frames"][0][4] = {1, 2, 3};
  write(tmp("not_xy.json"), not_xy);
  write(tmp("empty.json"), json{{"frames", json::array()}});
  std::filesystem::remove(tmp("never.json"));
  for (const char* p : {"wrong_k.json", "malformed.json", "nan.json", "not_xy.json", "empty.json", "missing.json"})
    EXPECT_EQ(run({"pose", tmp("bad_rig.json"), "--poses", tmp(p), "-o", tmp("never.json")}), 2) << p;
  write(tmp("good.json"), make_poses(rig, 1));
  EXPECT_EQ(run({"pose", tmp("missing_rig.json"), "--poses", tmp("good.json"), "-o", tmp("never.json")}), 2);
  aniclipart::core::write_file_atomic(tmp("broken_rig.json"), "{\"canvas\": [256, 256], \"keypoints\": ");
  EXPECT_EQ(run({"pose", tmp("broken_rig.json"), "--poses", tmp("good.json"), "-o", tmp("never.json")}), 2);
  // A layer with a single handle cannot be posed by ARAP.
  json one = rig;
  one["layers"][0]["keypoint_indices"] = {0};
  one["layers"][0]["keypoint_vertices"] = {rig["layers"][0]["keypoint_vertices"][0]};
  write(tmp("one_handle.json"), one);
  EXPECT_EQ(run({"pose", tmp("one_handle.json"), "--poses", tmp("good.json"), "-o", tmp("never.json")}), 2);
  EXPECT_EQ(run({"pose", tmp("bad_rig.json"), "--poses", tmp("good.json"), "-o", tmp("never.json"), "--method", "x"}), 1);
  EXPECT_FALSE(std::filesystem::exists(tmp("never.json")));
}

}  // namespace
