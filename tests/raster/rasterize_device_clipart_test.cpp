// The device rasterizer's kernels (run on the host) against the CPU kernels on real SVG files: the
// conformance set (gradients, groups, element opacity, strokes, fill rules) and openclipart drawings.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "aniclipart/svg/read_svg.h"
#include "device_compare.h"
#include "test_paths.h"

namespace fs = std::filesystem;
using namespace aniclipart;

namespace {

void compare_file(const std::string& file, int size) {
  SCOPED_TRACE(file);
  const svg::Scene scene = svg::read_svg_file(file);
  const test::Case c = test::make_case(scene, size, size, 2, at::kDouble);
  test::compare_with_cpu<double>(c, 1e-12, 1e-10);
}

}  // namespace

TEST(rasterize_device, host_backend_equals_cpu_kernels_on_the_conformance_svgs) {
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(test::data_path("conformance")))
    if (e.path().extension() == ".svg") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  ASSERT_GE(files.size(), 10u);
  for (const auto& f : files) compare_file(f, 64);
}

TEST(rasterize_device, host_backend_equals_cpu_kernels_on_openclipart) {
  const std::vector<std::string> rel = {"recreation/toys/wagon_01.svg", "people/a_happy_boy_01.svg",
                                        "people/3_faces_lumen_design_stu_01.svg"};
  for (const auto& r : rel) {
    const std::string f = test::openclipart_path(r);
    if (!fs::exists(f)) GTEST_SKIP() << f << " is missing (scripts/setup.sh installs openclipart-svg)";
    compare_file(f, 96);
  }
}
