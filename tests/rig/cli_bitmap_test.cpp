// The CLI on PNG input, driven through CLI11 as main() does: `rig in.png`, `pose` of a bitmap rig
// with --frames-dir (texture warp), and the refusals of vector-only options and commands (exit 2).
#include <CLI/CLI.hpp>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "aniclipart/core/atomic_file.h"
#include "aniclipart/core/error.h"
#include "aniclipart/imageio/png.h"
#include "aniclipart/raster/render.h"
#include "aniclipart/svg/normalize.h"
#include "aniclipart/svg/read_svg.h"
#include "commands.h"
#include "support/cli_runner.h"
#include "test_paths.h"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct CliRun {
  int code = -1;
  std::string error;
};

CliRun run(std::vector<std::string> args) {
  CLI::App app{"test", "aniclipart"};
  app.require_subcommand(1);
  aniclipart::cli::add_rig_command(app);
  aniclipart::cli::add_pose_command(app);
  aniclipart::cli::add_normalize_command(app);
  std::reverse(args.begin(), args.end());
  CliRun r;
  try {
    app.parse(args);
    r.code = 0;
  } catch (const CLI::ParseError&) {
    r.code = 1;
  } catch (const aniclipart::Error& e) {
    r.error = e.what();
    r.code = e.exit_code();
  }
  return r;
}

// Each test has its own scratch folder: CTest runs the tests in parallel.
fs::path scratch() { return aniclipart::test::scratch_dir("rig_cli_bitmap"); }

// The dancer example rendered at `size` px (straight RGBA PNG with a transparent background).
aniclipart::imageio::ImageRgba8 dancer_image(int size) {
  const auto scene = aniclipart::svg::normalize(
      aniclipart::svg::read_svg_file(std::string(ANICLIPART_SOURCE_DIR) + "/examples/clipart/dancer.svg"));
  const at::Tensor rgba =
      aniclipart::raster::to_straight_rgba8(aniclipart::raster::render_scene(scene, aniclipart::raster::fit_options(scene, size, size)))
          .contiguous();
  aniclipart::imageio::ImageRgba8 img;
  img.width = img.height = size;
  img.pixels.assign(rgba.data_ptr<uint8_t>(), rgba.data_ptr<uint8_t>() + rgba.numel());
  return img;
}

TEST(RigCommandPng, RigsAPngAndPosesItIntoFrames) {
  const fs::path d = scratch();
  const std::string png = (d / "dancer.png").string(), rig = (d / "rig.json").string();
  aniclipart::imageio::write_png(png, dancer_image(512));
  // --max-area 120: a coarse mesh keeps the ARAP precompute of `pose` short.
  ASSERT_EQ(run({"rig", png, "-o", rig, "--max-area", "120", "--export-keypoints", (d / "k.svg").string(), "--export-skeleton",
                 (d / "s.txt").string()}).code,
            0);
  const json j = json::parse(aniclipart::core::read_file(rig));
  EXPECT_EQ(j["source"]["kind"], "png");
  EXPECT_EQ(j["source"]["width"], 512);
  EXPECT_DOUBLE_EQ(j["source"]["texture_scale"].get<double>(), 2.0);
  EXPECT_EQ(j["canvas"], json({256, 256}));
  ASSERT_EQ(j["layers"].size(), 1u);
  EXPECT_GE(j["keypoints"].size(), 3u);
  // Given keypoints: the exported ones (canvas px, viewBox = canvas) give the same keypoints back.
  const std::string rig2 = (d / "rig2.json").string();
  ASSERT_EQ(run({"rig", png, "-o", rig2, "--max-area", "120", "--keypoints", (d / "k.svg").string(), "--skeleton", (d / "s.txt").string()}).code, 0);
  const json j2 = json::parse(aniclipart::core::read_file(rig2));
  ASSERT_EQ(j2["keypoints"].size(), j["keypoints"].size());
  for (size_t k = 0; k < j["keypoints"].size(); ++k)
    for (int c = 0; c < 2; ++c)
      EXPECT_NEAR(j2["keypoints"][k][c].get<double>(), j["keypoints"][k][c].get<double>(), 1e-3);
  EXPECT_EQ(j2["automatic"], false);
  // Pose: frame 0 at rest, frame 1 moved; frames rendered by the texture warp.
  json frames = json::array();
  for (int f = 0; f < 2; ++f) {
    json fr = json::array();
    for (size_t k = 0; k < j["keypoints"].size(); ++k)
      fr.push_back({j["keypoints"][k][0].get<double>() + (f ? 3.0 : 0.0), j["keypoints"][k][1].get<double>()});
    frames.push_back(fr);
  }
  aniclipart::core::write_file_atomic((d / "poses.json").string(), json({{"frames", frames}}).dump());
  const fs::path fd = d / "frames";
  ASSERT_EQ(run({"pose", rig, "--poses", (d / "poses.json").string(), "-o", (d / "out.json").string(), "--frames-dir",
                 fd.string()}).code,
            0);
  const json out = json::parse(aniclipart::core::read_file((d / "out.json").string()));
  ASSERT_EQ(out["layers"].size(), 1u);
  EXPECT_EQ(out["layers"][0]["vertices"].size(), 2u);
  const auto f0 = aniclipart::imageio::read_png((fd / "frame_0000.png").string());
  const auto f1 = aniclipart::imageio::read_png((fd / "frame_0001.png").string());
  ASSERT_EQ(f0.width, 256);
  ASSERT_EQ(f0.height, 256);
  // Frame 0 is the 2× image box-filtered to 256 (rounding of two PNG conversions apart); frame 1 moved 3 px right.
  const auto src = dancer_image(256);
  double diff0 = 0, shifted = 0, unshifted = 0;
  for (int y = 0; y < 256; ++y)
    for (int x = 3; x < 256; ++x) {
      const size_t i = (static_cast<size_t>(y) * 256 + x) * 4 + 3, i3 = i - 12;
      diff0 += std::abs(f0.pixels[i] - src.pixels[i]);
      shifted += std::abs(f1.pixels[i] - f0.pixels[i3]);
      unshifted += std::abs(f1.pixels[i] - f0.pixels[i]);
    }
  const double n = 256.0 * 253;
  EXPECT_LT(diff0 / n, 1.0);  // mean alpha difference below 1/255
  EXPECT_LT(shifted / n, 0.25 * unshifted / n);
}

TEST(RigCommandPng, VectorOnlyOptionsAndCommandsRefuseAPng) {
  const fs::path d = scratch();
  const std::string png = (d / "dancer.png").string();
  aniclipart::imageio::write_png(png, dancer_image(128));
  for (const std::vector<std::string> extra : {std::vector<std::string>{"--layers", "auto"}, {"--subdivide"},
                                               {"--overlay", (d / "o.png").string()}}) {
    std::vector<std::string> args{"rig", png, "-o", (d / "x.json").string()};
    args.insert(args.end(), extra.begin(), extra.end());
    const CliRun r = run(args);
    EXPECT_EQ(r.code, 2) << extra[0];
    EXPECT_NE(r.error.find(png), std::string::npos) << r.error;
    EXPECT_NE(r.error.find(extra[0]), std::string::npos) << r.error;
  }
  const CliRun n = run({"normalize", png, "-o", (d / "x.svg").string()});
  EXPECT_EQ(n.code, 2);
  EXPECT_NE(n.error.find(png + ": is a PNG"), std::string::npos) << n.error;
  EXPECT_FALSE(fs::exists(d / "x.json"));
  EXPECT_FALSE(fs::exists(d / "x.svg"));
}

TEST(RigCommandPng, OpaqueOrTransparentPngIsBadInputNamingTheFile) {
  const fs::path d = scratch();
  aniclipart::imageio::ImageRgba8 img;
  img.width = img.height = 16;
  img.pixels.assign(16 * 16 * 4, 255);
  const std::string opaque = (d / "opaque.png").string(), clear = (d / "clear.png").string();
  aniclipart::imageio::write_png(opaque, img);
  for (size_t i = 3; i < img.pixels.size(); i += 4) img.pixels[i] = 0;
  aniclipart::imageio::write_png(clear, img);
  CliRun r = run({"rig", opaque, "-o", (d / "x.json").string()});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.error.find(opaque + ": the PNG has no transparency"), std::string::npos) << r.error;
  r = run({"rig", clear, "-o", (d / "x.json").string()});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.error.find(clear + ": the PNG is fully transparent"), std::string::npos) << r.error;
  // A file named .png that is not one.
  aniclipart::core::write_file_atomic((d / "fake.png").string(), "<svg/>");
  r = run({"rig", (d / "fake.png").string(), "-o", (d / "x.json").string()});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.error.find("fake.png: not a PNG file"), std::string::npos) << r.error;
  EXPECT_FALSE(fs::exists(d / "x.json"));
}

}  // namespace
