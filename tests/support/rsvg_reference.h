// Reference renders from librsvg (the rsvg-convert tool of Debian's librsvg2-bin), and image
// comparison in premultiplied RGBA, for the renderer's agreement tests.
#pragma once

#include <ATen/ATen.h>

#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>

#include "aniclipart/imageio/png.h"

namespace aniclipart::test {

/// True when rsvg-convert can be run.
inline bool have_rsvg_convert() { return std::system("rsvg-convert --version >/dev/null 2>&1") == 0; }

/// Renders `svg_path` with rsvg-convert (extra options such as "-w 256 -h 256 -a") into a PNG at
/// `png_path`; nullopt when rsvg-convert fails on the file.
inline std::optional<imageio::ImageRgba8> rsvg_render(const std::string& svg_path, const std::string& png_path,
                                                      const std::string& options = "") {
  const std::string cmd = "rsvg-convert " + options + " '" + svg_path + "' -o '" + png_path + "' 2>/dev/null";
  if (std::system(cmd.c_str()) != 0) return std::nullopt;
  auto img = imageio::read_png(png_path);
  std::remove(png_path.c_str());
  return img;
}

/// Straight 8-bit RGBA → premultiplied float RGBA [H, W, 4] in [0, 1].
inline at::Tensor premultiplied(const imageio::ImageRgba8& img) {
  at::Tensor t = at::empty({img.height, img.width, 4}, at::kByte);
  std::copy(img.pixels.begin(), img.pixels.end(), t.data_ptr<uint8_t>());
  at::Tensor f = t.to(at::kFloat) / 255.0f;
  at::Tensor a = f.slice(2, 3, 4);
  return at::cat({f.slice(2, 0, 3) * a, a}, 2);
}

/// Mean absolute difference of two premultiplied images, in units of 1/255.
inline double mean_abs_diff_255(const at::Tensor& a, const at::Tensor& b) {
  return (a - b).abs().mean().item<double>() * 255.0;
}

}  // namespace aniclipart::test
