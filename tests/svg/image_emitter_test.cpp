// <image>: raster pictures become a rectangle filled with a picture paint (placed by
// preserveAspectRatio, clipped to the viewport), SVG documents are embedded as paths, and missing,
// hostile or cyclic references draw nothing with a warning.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "aniclipart/core/atomic_file.h"
#include "aniclipart/imageio/png.h"
#include "aniclipart/svg/geometry.h"
#include "aniclipart/svg/read_svg.h"
#include "test_paths.h"

using namespace aniclipart;
using namespace aniclipart::svg;

namespace {

std::string base64(const std::string& b) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string o;
  for (size_t i = 0; i < b.size(); i += 3) {
    const unsigned n = static_cast<unsigned char>(b[i]) << 16 |
                       (i + 1 < b.size() ? static_cast<unsigned char>(b[i + 1]) << 8 : 0) |
                       (i + 2 < b.size() ? static_cast<unsigned char>(b[i + 2]) : 0);
    o += k[n >> 18 & 63];
    o += k[n >> 12 & 63];
    o += i + 1 < b.size() ? k[n >> 6 & 63] : '=';
    o += i + 2 < b.size() ? k[n & 63] : '=';
  }
  return o;
}

// A 4 × 2 PNG: left half red, right half blue, as a data: URI.
std::string png_uri() {
  imageio::ImageRgba8 img{4, 2, {}};
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 4; ++x) {
      const bool left = x < 2;
      img.pixels.insert(img.pixels.end(), {uint8_t(left ? 255 : 0), 0, uint8_t(left ? 0 : 255), 255});
    }
  return "data:image/png;base64," + base64(imageio::encode_png(img));
}

Box path_box(const Path& p) {
  Box b;
  for (const auto& c : p.contours)
    for (const auto& v : c.points) b.add(v);
  return b;
}

}  // namespace

TEST(read_svg_image, a_png_becomes_a_rectangle_with_a_picture_paint) {
  const Scene s = read_svg_string(
      "<svg xmlns='http://www.w3.org/2000/svg' width='100' height='100'>"
      "<image id='pic' x='10' y='20' width='40' height='20' href='" + png_uri() + "'/></svg>",
      "t.svg");
  ASSERT_EQ(s.paths.size(), 1u);
  const Path& p = s.paths[0];
  EXPECT_EQ(p.element, "image");
  ASSERT_EQ(p.fill.kind, Paint::Kind::Image);
  ASSERT_TRUE(p.fill.image.picture);
  EXPECT_EQ(p.fill.image.picture->width, 4);
  EXPECT_EQ(p.fill.image.picture->height, 2);
  // 4 × 2 texels onto 40 × 20 px at (10, 20): scale 10.
  const Affine& m = p.fill.image.to_canvas;
  EXPECT_DOUBLE_EQ(m.a, 10);
  EXPECT_DOUBLE_EQ(m.d, 10);
  EXPECT_DOUBLE_EQ(m.e, 10);
  EXPECT_DOUBLE_EQ(m.f, 20);
  const Box b = path_box(p);
  EXPECT_DOUBLE_EQ(b.x0, 10);
  EXPECT_DOUBLE_EQ(b.x1, 50);
  EXPECT_DOUBLE_EQ(b.y0, 20);
  EXPECT_DOUBLE_EQ(b.y1, 40);
  EXPECT_TRUE(s.warnings.empty());
}

TEST(read_svg_image, preserve_aspect_ratio_meet_fits_and_slice_clips_to_the_viewport) {
  auto read = [&](const std::string& par) {
    return read_svg_string("<svg xmlns='http://www.w3.org/2000/svg' width='100' height='100'>"
                           "<image width='40' height='40' preserveAspectRatio='" + par + "' href='" + png_uri() +
                               "'/></svg>",
                           "t.svg");
  };
  const Scene meet = read("xMidYMid meet");  // 40 × 20, centred vertically
  Box b = path_box(meet.paths[0]);
  EXPECT_DOUBLE_EQ(b.y0, 10);
  EXPECT_DOUBLE_EQ(b.y1, 30);
  const Scene slice = read("xMinYMin slice");  // 80 × 40 picture, clipped to the 40 × 40 viewport
  b = path_box(slice.paths[0]);
  EXPECT_DOUBLE_EQ(b.x1, 40);
  EXPECT_DOUBLE_EQ(slice.paths[0].fill.image.to_canvas.a, 20);
  const Scene none = read("none");  // stretched: 10 × 20 per texel
  EXPECT_DOUBLE_EQ(none.paths[0].fill.image.to_canvas.a, 10);
  EXPECT_DOUBLE_EQ(none.paths[0].fill.image.to_canvas.d, 20);
}

TEST(read_svg_image, missing_size_is_the_natural_size_and_image_rendering_is_read) {
  const Scene s = read_svg_string("<svg xmlns='http://www.w3.org/2000/svg' width='100' height='100'>"
                                  "<image width='8' style='image-rendering:pixelated' href='" + png_uri() +
                                      "'/></svg>",
                                  "t.svg");
  const Box b = path_box(s.paths[0]);
  EXPECT_DOUBLE_EQ(b.x1, 8);
  EXPECT_DOUBLE_EQ(b.y1, 4);  // height from the picture's aspect ratio
  EXPECT_FALSE(s.paths[0].fill.image.smooth);
}

TEST(read_svg_image, an_svg_document_is_embedded_as_paths_clipped_to_the_viewport) {
  const std::string inner = "<svg xmlns='http://www.w3.org/2000/svg' viewBox='0 0 10 10'>"
                            "<rect width='10' height='10' fill='red'/><circle cx='5' cy='5' r='8'/></svg>";
  const Scene s = read_svg_string("<svg xmlns='http://www.w3.org/2000/svg' width='100' height='100'>"
                                  "<image id='doc' x='10' y='10' width='50' height='50' href='data:image/svg+xml;base64," +
                                      base64(inner) + "'/></svg>",
                                  "t.svg");
  // The two shapes, then the viewport clip (the circle reaches outside).
  ASSERT_GE(s.paths.size(), 2u);
  EXPECT_EQ(s.paths[0].element, "rect");
  EXPECT_EQ(s.paths[0].fill.kind, Paint::Kind::Solid);
  const Box b = path_box(s.paths[0]);
  EXPECT_DOUBLE_EQ(b.x0, 10);
  EXPECT_DOUBLE_EQ(b.x1, 60);
  bool clipped = false;
  for (const auto& g : s.opacity_groups) clipped |= g.role == OpacityGroup::Role::MaskAlpha;
  EXPECT_TRUE(clipped);
}

TEST(read_svg_image, files_next_to_the_document_are_read_and_absent_or_cyclic_ones_warn) {
  const std::string dir = test::temp_dir() + "/aniclipart_image_test";
  std::system(("mkdir -p " + dir).c_str());
  imageio::ImageRgba8 img{2, 2, std::vector<uint8_t>(16, 200)};
  imageio::write_png(dir + "/pic.png", img);
  core::write_file_atomic(dir + "/a.svg", "<svg xmlns='http://www.w3.org/2000/svg' width='10' height='10'>"
                                          "<image width='10' height='10' href='pic.png'/>"
                                          "<image width='10' height='10' href='missing.png'/>"
                                          "<image width='10' height='10' href='https://example.com/x.png'/>"
                                          "<image width='10' height='10' href='a.svg'/></svg>");
  const Scene s = read_svg_file(dir + "/a.svg");
  size_t pictures = 0;
  for (const auto& p : s.paths) pictures += p.fill.kind == Paint::Kind::Image;
  EXPECT_EQ(pictures, 2u);  // pic.png, and pic.png inside the one level of a.svg shown by itself
  std::string all;
  for (const auto& w : s.warnings) all += w + "\n";
  EXPECT_NE(all.find("missing"), std::string::npos) << all;
  EXPECT_NE(all.find("network"), std::string::npos) << all;
  EXPECT_NE(all.find("cycle"), std::string::npos) << all;
}

TEST(read_svg_image, a_document_in_a_data_uri_does_not_reach_files_and_corrupt_pictures_warn) {
  const std::string inner = "<svg xmlns='http://www.w3.org/2000/svg' width='10' height='10'>"
                            "<image width='10' height='10' href='/etc/hostname'/></svg>";
  const Scene s = read_svg_string("<svg xmlns='http://www.w3.org/2000/svg' width='10' height='10'>"
                                  "<image width='10' height='10' href='data:image/svg+xml;base64," + base64(inner) +
                                      "'/><image width='10' height='10' href='data:image/png;base64,iVBORw0KGgoAAAA'/>"
                                      "</svg>",
                                  "t.svg");
  EXPECT_TRUE(s.paths.empty());
  std::string all;
  for (const auto& w : s.warnings) all += w + "\n";
  EXPECT_NE(all.find("data: URI not drawn"), std::string::npos) << all;
  EXPECT_NE(all.find("cannot be decoded"), std::string::npos) << all;
}

TEST(read_svg_file, reads_gzip_compressed_svgz) {
  const Scene s = read_svg_file(test::data_path("resvg/resources/image.svgz"));
  EXPECT_GT(s.paths.size(), 3u);
}
