// Conformance set: hand-written SVGs covering the features in scope (shapes, paths, fill rules,
// strokes, gradients, opacity, structure, styles, transforms, colours, units), each with a reference
// render from librsvg 2.54 (tests/data/conformance/<name>.png, made by rsvg-convert and checked by
// eye where librsvg is right). Every file must agree within 1/255 mean absolute difference.
#include <ATen/ATen.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "aniclipart/raster/render.h"
#include "aniclipart/svg/document_size.h"
#include "aniclipart/svg/read_svg.h"
#include "support/rsvg_reference.h"
#include "test_paths.h"

namespace fs = std::filesystem;
using namespace aniclipart;

namespace {

std::vector<std::string> conformance_files() {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(test::data_path("conformance")))
    if (e.path().extension() == ".svg") out.push_back(e.path().stem().string());
  std::sort(out.begin(), out.end());
  return out;
}

class Conformance : public testing::TestWithParam<std::string> {};

}  // namespace

TEST_P(Conformance, agrees_with_reference_render) {
  const std::string base = test::data_path("conformance/" + GetParam());
  const svg::Scene scene = svg::read_svg_file(base + ".svg");
  EXPECT_TRUE(scene.warnings.empty()) << "conformance files use supported features only: " << scene.warnings[0];
  const svg::PixelSize px = svg::rsvg_output_size(scene.width, scene.height);
  raster::RenderOptions o = raster::fit_options(scene, px.width, px.height);
  o.view = svg::Affine{};  // natural size: canvas pixels are output pixels
  const at::Tensor ours = raster::render_scene(scene, o);
  const imageio::ImageRgba8 ref = imageio::read_png(base + ".png");
  ASSERT_EQ(ref.width, px.width);
  ASSERT_EQ(ref.height, px.height);
  imageio::ImageRgba8 ours8{px.width, px.height, {}};
  const at::Tensor b = raster::to_straight_rgba8(ours);
  ours8.pixels.assign(b.data_ptr<uint8_t>(), b.data_ptr<uint8_t>() + b.numel());
  const double mad = test::mean_abs_diff_255(test::premultiplied(ours8), test::premultiplied(ref));
  RecordProperty("mean_abs_diff_255", std::to_string(mad));
  EXPECT_LE(mad, 1.0) << GetParam();
}

INSTANTIATE_TEST_SUITE_P(svg_features, Conformance, testing::ValuesIn(conformance_files()),
                         [](const testing::TestParamInfo<std::string>& i) { return i.param; });
