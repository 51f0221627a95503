// The importer against librsvg (label: slow): rsvg-convert renders each sampled openclipart file and
// the SVG that write_svg(read_svg_file(file)) produces; the two PNGs must agree. Disagreement is
// expected only for the features the scene does not represent (patterns, clipping, masks, filters,
// images, text, non-uniform stroke scaling), so the test requires agreement on 90% of the files and
// prints the rest.
#include <gtest/gtest.h>

#include <png.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "aniclipart/core/error.h"
#include "aniclipart/svg/read_svg.h"
#include "aniclipart/svg/write_svg.h"
#include "corpus_common.h"
#include "test_paths.h"

namespace fs = std::filesystem;
using namespace aniclipart;

namespace {

struct Image {
  unsigned w = 0, h = 0;
  std::vector<unsigned char> rgba;
};

bool load_png(const std::string& path, Image& out) {
  png_image im;
  std::memset(&im, 0, sizeof im);
  im.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&im, path.c_str())) return false;
  im.format = PNG_FORMAT_RGBA;
  out.rgba.resize(PNG_IMAGE_SIZE(im));
  if (!png_image_finish_read(&im, nullptr, out.rgba.data(), 0, nullptr)) return false;
  out.w = im.width;
  out.h = im.height;
  return true;
}

bool render(const std::string& svg, const std::string& png) {
  const std::string cmd = "timeout 60 rsvg-convert '" + svg + "' -o '" + png + "' 2>/dev/null";
  return std::system(cmd.c_str()) == 0;
}

// Fraction of pixels where some channel differs by more than 64/255; -1 when sizes differ.
double bad_fraction(const Image& a, const Image& b) {
  if (a.w != b.w || a.h != b.h) return -1;
  size_t bad = 0;
  for (size_t i = 0; i < static_cast<size_t>(a.w) * a.h; ++i) {
    int m = 0;
    for (int c = 0; c < 4; ++c) m = std::max(m, std::abs(int(a.rgba[4 * i + c]) - int(b.rgba[4 * i + c])));
    if (m > 64) ++bad;
  }
  return static_cast<double>(bad) / (static_cast<double>(a.w) * a.h);
}

}  // namespace

TEST(read_svg_file, agrees_with_librsvg_on_sampled_openclipart) {
  const auto files = svg::test::every_nth(svg::test::svg_files_under(test::openclipart_path("")), 100);
  if (files.empty()) GTEST_SKIP() << "openclipart-svg is not installed";
  if (std::system("rsvg-convert --version > /dev/null 2>&1") != 0) GTEST_SKIP() << "rsvg-convert is not installed";
  const fs::path dir = fs::path(test::temp_dir()) / "aniclipart_svg_rsvg_test";
  fs::create_directories(dir);
  const std::string ours = (dir / "ours.svg").string(), a = (dir / "a.png").string(), b = (dir / "b.png").string();
  size_t compared = 0, agree = 0;
  for (const std::string& f : files) {
    svg::Scene s;
    try {
      s = svg::read_svg_file(f);
    } catch (const Error&) {
      continue;
    }
    std::ofstream(ours) << svg::write_svg(s);
    if (!render(f, a)) continue;  // rsvg-convert refuses the original: nothing to compare
    ASSERT_TRUE(render(ours, b)) << "rsvg-convert refuses write_svg's output for " << f;
    Image ia, ib;
    ASSERT_TRUE(load_png(a, ia) && load_png(b, ib)) << f;
    const double bad = bad_fraction(ia, ib);
    EXPECT_GE(bad, 0) << f << ": PNG sizes differ: " << ia.w << "x" << ia.h << " vs " << ib.w << "x" << ib.h;
    ++compared;
    if (bad >= 0 && bad <= 0.005) {
      ++agree;
    } else {
      std::printf("  differs: %.4f of the pixels: %s (%zu warnings%s%s)\n", bad, f.c_str(), s.warnings.size(),
                  s.warnings.empty() ? "" : ", first: ", s.warnings.empty() ? "" : s.warnings[0].c_str());
    }
  }
  std::printf("librsvg agreement: %zu of %zu files within 0.5%% of pixels\n", agree, compared);
  EXPECT_GE(agree * 10, compared * 9);
}
