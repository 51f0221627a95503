// PNG files (libpng): 8-bit straight RGBA in, 8-bit straight RGBA out.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace aniclipart::imageio {

/// An 8-bit image with straight (not premultiplied) alpha, row-major, 4 bytes per pixel (RGBA).
struct ImageRgba8 {
  int width = 0, height = 0;
  std::vector<uint8_t> pixels;  ///< width·height·4 bytes
};

/// Encodes `image` as PNG bytes (RGBA, 8 bits per channel).
std::string encode_png(const ImageRgba8& image);

/// `image` as a "data:image/png;base64,…" URI (SVG <image> href, Lottie image assets).
std::string png_data_uri(const ImageRgba8& image);

/// Writes `image` to `path` atomically (temporary file, then rename). Throws Error(BadInput) naming
/// the path if it cannot be written.
void write_png(const std::string& path, const ImageRgba8& image);

/// Reads any PNG (gray, palette, 16-bit, with or without alpha) as 8-bit RGBA. Throws
/// Error(BadInput) naming the file when it is missing or not a valid PNG.
ImageRgba8 read_png(const std::string& path);

/// The same from PNG bytes in memory; errors name `name` (a file, or e.g. "rig.json (source)"),
/// with libpng's message. Images above `max_pixels` pixels are refused before any pixel is
/// allocated (libpng's own limit: 32768 per side).
ImageRgba8 decode_png(const std::string& bytes, const std::string& name, double max_pixels = 1e9);

/// True when `path` can be read and starts with the PNG signature (the 8 magic bytes).
bool is_png_file(const std::string& path);

}  // namespace aniclipart::imageio
