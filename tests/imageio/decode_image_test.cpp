// The decoders read resvg's test pictures (tests/data/resvg/resources: the same 100 × 100 drawing
// as PNG, JPEG, GIF and WebP), and refuse broken data with the file's name in the message.
#include "aniclipart/imageio/decode_image.h"

#include <gtest/gtest.h>

#include <cmath>

#include "aniclipart/core/atomic_file.h"
#include "aniclipart/core/error.h"
#include "test_paths.h"

namespace aniclipart::imageio {
namespace {

std::string resource(const std::string& name) { return core::read_file(test::data_path("resvg/resources/" + name)); }

// Mean |a − b| over the RGB of pixels both images show opaquely, 0–255.
double mean_rgb_difference(const ImageRgba8& a, const ImageRgba8& b) {
  double sum = 0;
  size_t n = 0;
  for (size_t i = 0; i < a.pixels.size(); i += 4) {
    if (a.pixels[i + 3] < 255 || b.pixels[i + 3] < 255) continue;
    for (int c = 0; c < 3; ++c) sum += std::abs(a.pixels[i + c] - b.pixels[i + c]);
    n += 3;
  }
  return n ? sum / n : 1e9;
}

TEST(sniff_image_format, tells_the_formats_apart_by_their_magic_numbers) {
  EXPECT_EQ(sniff_image_format(resource("image.png")), ImageFormat::Png);
  EXPECT_EQ(sniff_image_format(resource("image.jpg")), ImageFormat::Jpeg);
  EXPECT_EQ(sniff_image_format(resource("image.gif")), ImageFormat::Gif);
  EXPECT_EQ(sniff_image_format(resource("image.webp")), ImageFormat::Webp);
  EXPECT_EQ(sniff_image_format(resource("image.svg")), ImageFormat::Svg);
  EXPECT_EQ(sniff_image_format(resource("image.svgz")), ImageFormat::Svgz);
  EXPECT_EQ(sniff_image_format("\xef\xbb\xbf  \n<svg/>"), ImageFormat::Svg);
  EXPECT_EQ(sniff_image_format("hello"), ImageFormat::Unknown);
  EXPECT_STREQ(image_format_name(ImageFormat::Webp), "webp");
}

TEST(decode_raster_image, decodes_the_same_picture_from_png_jpeg_gif_and_webp) {
  const ImageRgba8 png = decode_raster_image(resource("image.png"), "image.png");
  ASSERT_GT(png.width, 0);
  for (const char* name : {"image.jpg", "image.gif", "image.webp"}) {
    const ImageRgba8 img = decode_raster_image(resource(name), name);
    EXPECT_EQ(img.width, png.width) << name;
    EXPECT_EQ(img.height, png.height) << name;
    ASSERT_EQ(img.pixels.size(), png.pixels.size()) << name;
    // Lossy JPEG and a 256-colour GIF stay close to the PNG; every format draws the same picture.
    EXPECT_LT(mean_rgb_difference(img, png), 12.0) << name;
  }
}

TEST(decode_raster_image, refuses_broken_data_naming_the_source) {
  const std::string jpeg = resource("image.jpg");
  try {  // cut inside the header

    decode_raster_image(jpeg.substr(0, 20), "pic.jpg");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("pic.jpg"), std::string::npos) << e.what();
  }
  EXPECT_THROW(decode_raster_image("not an image", "x.bin"), Error);
  EXPECT_THROW(decode_raster_image(resource("image.gif").substr(0, 13), "cut.gif"), Error);
  EXPECT_THROW(decode_raster_image(resource("image.webp").substr(0, 30), "cut.webp"), Error);
  // The pixel limit is checked before decoding.
  EXPECT_THROW(decode_raster_image(resource("image.png"), "big.png", 100), Error);
}

TEST(gunzip, inflates_svgz_and_refuses_corrupt_or_oversized_data) {
  const std::string svg = gunzip(resource("image.svgz"), "image.svgz", size_t(1) << 20);
  EXPECT_EQ(sniff_image_format(svg), ImageFormat::Svg);
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_THROW(gunzip(resource("image.svgz"), "image.svgz", 16), Error);
  std::string broken = resource("image.svgz");
  broken.resize(broken.size() / 2);
  EXPECT_THROW(gunzip(broken, "half.svgz", size_t(1) << 20), Error);
}

}  // namespace
}  // namespace aniclipart::imageio
