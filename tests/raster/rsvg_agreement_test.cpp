// Agreement with librsvg on real clipart: Debian's openclipart-svg (people, animals, plants, food)
// and npm's @twemoji/svg, rendered at most 256 px on the longer side.
#include <ATen/ATen.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "aniclipart/core/atomic_file.h"
#include "aniclipart/core/error.h"
#include "aniclipart/raster/render.h"
#include "aniclipart/svg/document_size.h"
#include "aniclipart/svg/read_svg.h"
#include "support/rsvg_reference.h"
#include "test_paths.h"

namespace fs = std::filesystem;
using namespace aniclipart;

namespace {

std::vector<std::string> sorted_svgs(const std::string& dir) {
  std::vector<std::string> out;
  if (!fs::exists(dir)) return out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file() && e.path().extension() == ".svg") out.push_back(e.path().string());
  std::sort(out.begin(), out.end());
  return out;
}

// Every k-th file so that about `n` remain.
std::vector<std::string> sample(std::vector<std::string> files, size_t n) {
  if (files.size() <= n) return files;
  std::vector<std::string> out;
  const double step = static_cast<double>(files.size()) / n;
  for (size_t i = 0; i < n; ++i) out.push_back(files[static_cast<size_t>(i * step)]);
  return out;
}

struct Outcome {
  std::string file;
  double mad = -1;      // mean absolute difference, 1/255 units; −1: not compared
  bool supported = true;  // no unsupported-feature warning
  std::string note;
};

Outcome compare_file(const std::string& file, const std::string& tmp_png) {
  Outcome r{file};
  svg::Scene scene;
  try {
    scene = svg::read_svg_file(file);
  } catch (const Error& e) {
    r.note = std::string("parse error: ") + e.what();
    return r;
  }
  r.supported = scene.warnings.empty();
  svg::OutputSizeRequest req;
  req.width = 256;
  req.height = 256;
  req.keep_aspect_ratio = true;
  const svg::PixelSize px = svg::rsvg_output_size(scene.width, scene.height, req);
  const svg::Vec2 exact = svg::rsvg_output_size_exact(scene.width, scene.height, req);
  raster::RenderOptions o;
  o.width = px.width;
  o.height = px.height;
  o.view = svg::Affine::scale(exact.x / scene.width, exact.y / scene.height);
  const at::Tensor ours = raster::render_scene(scene, o);
  const auto ref = test::rsvg_render(file, tmp_png, "-w 256 -h 256 -a");
  if (!ref) {
    r.note = "rsvg-convert failed";
    return r;
  }
  if (ref->width != px.width || ref->height != px.height) {
    r.note = "size differs: rsvg " + std::to_string(ref->width) + "x" + std::to_string(ref->height) + ", ours " +
             std::to_string(px.width) + "x" + std::to_string(px.height);
    return r;
  }
  // Compare after the same 8-bit quantization rsvg's PNG went through.
  const at::Tensor ours8 = test::premultiplied([&] {
    imageio::ImageRgba8 img{px.width, px.height, {}};
    const at::Tensor b = raster::to_straight_rgba8(ours);
    img.pixels.assign(b.data_ptr<uint8_t>(), b.data_ptr<uint8_t>() + b.numel());
    return img;
  }());
  r.mad = test::mean_abs_diff_255(ours8, test::premultiplied(*ref));
  return r;
}

}  // namespace

TEST(render_scene, agrees_with_librsvg_on_real_clipart) {
  if (!test::have_rsvg_convert()) GTEST_SKIP() << "rsvg-convert (librsvg2-bin) is not installed";
  std::vector<std::string> files;
  for (const char* cat : {"people", "animals", "plants", "food"}) {
    auto s = sample(sorted_svgs(test::openclipart_path(cat)), 60);
    files.insert(files.end(), s.begin(), s.end());
  }
  auto tw = sample(sorted_svgs(test::npm_clipart_path("@twemoji/svg")), 120);
  files.insert(files.end(), tw.begin(), tw.end());
  if (files.size() < 300) GTEST_SKIP() << "real clipart not installed (scripts/setup.sh installs it)";

  const std::string tmp = test::temp_dir() + "/aniclipart_rsvg_ref_" + std::to_string(::getpid()) + ".png";
  std::vector<Outcome> results;
  for (const auto& f : files) results.push_back(compare_file(f, tmp));

  std::vector<double> mads;
  size_t unsupported = 0, not_compared = 0, within = 0;
  std::vector<const Outcome*> worst;
  for (const auto& r : results) {
    if (r.mad < 0) {
      ++not_compared;
      std::printf("  not compared: %s (%s)\n", r.file.c_str(), r.note.c_str());
      continue;
    }
    if (!r.supported) {
      ++unsupported;
      continue;
    }
    mads.push_back(r.mad);
    if (r.mad <= 1.0) ++within;
    worst.push_back(&r);
  }
  std::sort(mads.begin(), mads.end());
  std::sort(worst.begin(), worst.end(), [](const Outcome* a, const Outcome* b) { return a->mad > b->mad; });
  ASSERT_FALSE(mads.empty());
  auto pct = [&](double q) { return mads[std::min(mads.size() - 1, static_cast<size_t>(q * (mads.size() - 1)))]; };
  std::printf("librsvg agreement: %zu files, %zu with only supported features compared, %zu with unsupported "
              "features, %zu not compared\n",
              results.size(), mads.size(), unsupported, not_compared);
  std::printf("mean |ours - librsvg| (premultiplied, 1/255): p10 %.3f  p50 %.3f  p90 %.3f  p99 %.3f  max %.3f\n",
              pct(0.1), pct(0.5), pct(0.9), pct(0.99), mads.back());
  std::printf("within 1/255: %zu of %zu (%.1f%%)\n", within, mads.size(), 100.0 * within / mads.size());
  for (size_t i = 0; i < std::min<size_t>(8, worst.size()); ++i)
    std::printf("  worst: %.3f  %s\n", worst[i]->mad, worst[i]->file.c_str());
  EXPECT_GE(mads.size(), 250u) << "too few files compared";
  EXPECT_GE(static_cast<double>(within) / mads.size(), 0.90);
}

TEST(render_scene, agrees_with_diffvg_peer_renders_of_twemoji) {
  // ../shared/peers/diffvg/twemoji_<cp>_8x8.png: DiffVG (box filter, 8×8 samples per pixel) at
  // 256×256. DiffVG and librsvg differ by 0.2–0.5/255 on these (one file 3.0/255).
  const std::vector<std::string> cps = {"1f40b", "1f40c", "1f40f", "1f410", "1f411", "1f414", "1f417",
                                        "1f41b", "1f41e", "1f420", "1f421", "1f424", "1f428", "1f42d", "1f43b"};
  size_t compared = 0;
  std::vector<double> mads;
  for (const auto& cp : cps) {
    const std::string svg_file = test::npm_clipart_path("@twemoji/svg/" + cp + ".svg");
    const std::string ref_file = test::shared_path("peers/diffvg/twemoji_" + cp + "_8x8.png");
    if (!fs::exists(svg_file) || !fs::exists(ref_file)) continue;
    const svg::Scene scene = svg::read_svg_file(svg_file);
    const at::Tensor ours = raster::render_scene(scene, raster::fit_options(scene, 256, 256));
    imageio::ImageRgba8 ours8{256, 256, {}};
    const at::Tensor b = raster::to_straight_rgba8(ours);
    ours8.pixels.assign(b.data_ptr<uint8_t>(), b.data_ptr<uint8_t>() + b.numel());
    const double mad = test::mean_abs_diff_255(test::premultiplied(ours8), test::premultiplied(imageio::read_png(ref_file)));
    std::printf("  twemoji %s: mean |ours - DiffVG 8x8| = %.3f/255\n", cp.c_str(), mad);
    mads.push_back(mad);
    ++compared;
  }
  if (compared == 0) GTEST_SKIP() << "twemoji or the DiffVG peer renders are not available";
  std::sort(mads.begin(), mads.end());
  std::printf("DiffVG agreement on %zu twemoji: median %.3f/255, max %.3f/255\n", compared, mads[mads.size() / 2],
              mads.back());
  EXPECT_LE(mads[mads.size() / 2], 1.0);
  EXPECT_LE(mads.back(), 4.0);
}

// Openclipart files that use clip paths, masks, patterns, markers, text, images or filters (found by
// their element names), each feature's files compared with librsvg: ≥ 90% of them must agree, and
// ≥ 90% of those without a warning (a feature still unsupported, or an image whose file is absent).
namespace {
void feature_agreement() {
  if (!test::have_rsvg_convert()) GTEST_SKIP() << "rsvg-convert (librsvg2-bin) is not installed";
  const std::vector<std::string> all = sorted_svgs(test::openclipart_path(""));
  if (all.size() < 1000) GTEST_SKIP() << "openclipart-svg is not installed (scripts/setup.sh installs it)";
  const std::vector<std::pair<const char*, const char*>> features = {
      {"clipPath", "<clipPath"}, {"mask", "<mask"},     {"pattern", "<pattern"}, {"marker", "<marker"},
      {"text", "<text"},         {"image", "<image"},   {"filter", "<filter"}};
  std::map<std::string, std::vector<std::string>> uses;
  for (const auto& f : all) {
    const std::string text = core::read_file(f);
    for (const auto& [name, tag] : features)
      if (text.find(tag) != std::string::npos || text.find(std::string("<svg:") + (tag + 1)) != std::string::npos)
        uses[name].push_back(f);
  }
  const std::string tmp = test::temp_dir() + "/aniclipart_feature_ref_" + std::to_string(::getpid()) + ".png";
  for (const auto& [name, tag] : features) {
    const std::vector<std::string>& files = uses[name];
    size_t compared = 0, within = 0, supported = 0, supported_within = 0;
    std::vector<std::pair<double, std::string>> worst;
    for (const auto& f : files) {
      const Outcome r = compare_file(f, tmp);
      if (r.mad < 0) continue;
      ++compared;
      within += r.mad <= 1.0;
      if (r.supported) {
        ++supported;
        supported_within += r.mad <= 1.0;
      }
      worst.emplace_back(r.mad, f);
    }
    std::sort(worst.rbegin(), worst.rend());
    std::printf("<%s>: %zu files use it, %zu compared: %zu within 1/255 (%.1f%%); without other unsupported "
                "features %zu of %zu (%.1f%%)\n",
                name, uses[name].size(), compared, within, 100.0 * within / std::max<size_t>(1, compared),
                supported_within, supported, 100.0 * supported_within / std::max<size_t>(1, supported));
    for (size_t i = 0; i < std::min<size_t>(5, worst.size()); ++i)
      std::printf("  worst: %.3f  %s\n", worst[i].first, worst[i].second.c_str());
    ASSERT_GT(compared, 0u) << name;
    EXPECT_GE(static_cast<double>(supported_within) / std::max<size_t>(1, supported), 0.90) << name;
    EXPECT_GE(static_cast<double>(within) / compared, 0.90) << name << ": all files using it";
  }
}

}  // namespace

TEST(render_scene, agrees_with_librsvg_on_openclipart_files_with_clips_masks_patterns_markers_text_images_filters) {
  feature_agreement();  // every such file: about 1000, 70 s
}
