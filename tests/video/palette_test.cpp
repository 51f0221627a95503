#include "aniclipart/video/palette.h"

#include <gtest/gtest.h>

#include <cmath>

#include "aniclipart/core/error.h"

using namespace aniclipart;
using video::ColorHistogram;
using video::Dither;
using video::PaletteMapper;

namespace {
// A w×h smooth gradient: r along x, g along y, b along the diagonal.
std::vector<uint8_t> gradient(int w, int h) {
  std::vector<uint8_t> rgb(static_cast<size_t>(w) * h * 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      uint8_t* p = rgb.data() + (static_cast<size_t>(y) * w + x) * 3;
      p[0] = static_cast<uint8_t>(255 * x / (w - 1));
      p[1] = static_cast<uint8_t>(255 * y / (h - 1));
      p[2] = static_cast<uint8_t>(255 * (x + y) / (w + h - 2));
    }
  return rgb;
}
double mean_abs(const std::vector<uint8_t>& rgb, const std::vector<uint8_t>& idx, const video::Palette& p) {
  double s = 0;
  for (size_t i = 0; i < idx.size(); ++i) {
    const video::Rgb8& c = p.colors[idx[i]];
    s += std::abs(rgb[3 * i] - c.r) + std::abs(rgb[3 * i + 1] - c.g) + std::abs(rgb[3 * i + 2] - c.b);
  }
  return s / (3.0 * idx.size());
}
}  // namespace

TEST(ColorHistogram, few_colours_give_an_exact_palette) {
  const std::vector<uint8_t> rgb = {10, 20, 30, 10, 20, 30, 200, 0, 0, 10, 20, 31};
  ColorHistogram h;
  h.add(rgb.data(), nullptr, 4);
  const video::Palette p = h.palette(256);
  EXPECT_TRUE(p.exact);
  ASSERT_EQ(p.colors.size(), 3u);
  PaletteMapper m(p);
  const auto idx = m.map(rgb.data(), nullptr, 4, 1, Dither::FloydSteinberg, 0);
  EXPECT_EQ(mean_abs(rgb, idx, p), 0);
}

TEST(ColorHistogram, masked_pixels_are_not_counted) {
  const std::vector<uint8_t> rgb = {1, 2, 3, 9, 9, 9};
  const std::vector<uint8_t> mask = {1, 0};
  ColorHistogram h;
  h.add(rgb.data(), mask.data(), 2);
  const auto p = h.palette(256);
  ASSERT_EQ(p.colors.size(), 1u);
  EXPECT_EQ(p.colors[0], (video::Rgb8{1, 2, 3}));
}

TEST(ColorHistogram, median_cut_of_a_gradient_fills_the_palette_with_small_error) {
  const int w = 256, h = 256;
  const auto rgb = gradient(w, h);
  ColorHistogram hist;
  hist.add(rgb.data(), nullptr, rgb.size() / 3);
  const auto p = hist.palette(256);
  EXPECT_FALSE(p.exact);
  EXPECT_EQ(p.colors.size(), 256u);
  PaletteMapper m(p);
  const double err = mean_abs(rgb, m.map(rgb.data(), nullptr, w, h, Dither::None, 0), p);
  // 65536 colours in 256 boxes: about 6.3 levels per box side, mean |Δ| near a quarter of that.
  EXPECT_LE(err, 4.0);
  EXPECT_GT(err, 0.5);
  const auto p16 = hist.palette(16);
  EXPECT_EQ(p16.colors.size(), 16u);
  EXPECT_GT(mean_abs(rgb, PaletteMapper(p16).map(rgb.data(), nullptr, w, h, Dither::None, 0), p16), err);
}

TEST(PaletteMapper, dithering_keeps_the_local_mean_colour_where_nearest_cannot) {
  // Grey 100 with a palette of 90 and 110 only: nearest gives a flat 90 or 110, dithering mixes.
  const int w = 64, h = 64;
  std::vector<uint8_t> rgb(static_cast<size_t>(w) * h * 3, 100);
  video::Palette p;
  p.colors = {{90, 90, 90}, {110, 110, 110}};
  for (Dither d : {Dither::None, Dither::Ordered, Dither::FloydSteinberg}) {
    PaletteMapper m(p);
    const auto idx = m.map(rgb.data(), nullptr, w, h, d, 0);
    double mean = 0;
    for (uint8_t i : idx) mean += p.colors[i].r;
    mean /= idx.size();
    if (d == Dither::None)
      EXPECT_GE(std::abs(mean - 100), 9.9);
    else
      EXPECT_NEAR(mean, 100, 1.0) << int(d);
  }
}

TEST(PaletteMapper, masked_pixels_get_the_masked_index) {
  const std::vector<uint8_t> rgb = {0, 0, 0, 255, 255, 255};
  const std::vector<uint8_t> mask = {0, 1};
  video::Palette p;
  p.colors = {{0, 0, 0}, {255, 255, 255}, {9, 9, 9}};
  PaletteMapper m(p);
  EXPECT_EQ(m.map(rgb.data(), mask.data(), 2, 1, Dither::FloydSteinberg, 2), (std::vector<uint8_t>{2, 1}));
  EXPECT_EQ(m.nearest(250, 240, 251), 1);
}

TEST(ColorHistogram, palette_size_outside_1_to_256_is_a_usage_error) {
  ColorHistogram h;
  EXPECT_THROW(h.palette(0), Error);
  EXPECT_THROW(h.palette(257), Error);
}
