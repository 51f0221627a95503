// Raster images in memory (PNG, JPEG, GIF, WebP) decoded to 8-bit straight RGBA — the pictures that
// SVG <image> elements embed or link — and the sniffing that tells them (and SVG documents) apart.
#pragma once

#include <string>

#include "aniclipart/imageio/png.h"

namespace aniclipart::imageio {

enum class ImageFormat { Unknown, Png, Jpeg, Gif, Webp, Svg, Svgz };

/// The format of `bytes` from its magic numbers (PNG, JPEG, GIF87a/89a, RIFF…WEBP, gzip → Svgz),
/// or Svg when it starts (after an optional BOM and white space) with '<'. Unknown otherwise.
ImageFormat sniff_image_format(const std::string& bytes);

/// "png", "jpeg", "gif", "webp", "svg", "svgz" or "unknown".
const char* image_format_name(ImageFormat format);

/// Decodes a PNG, JPEG (baseline/progressive, gray, RGB, CMYK), GIF (the first frame on its logical
/// screen, with its transparent colour) or WebP (lossy or lossless, still or the first frame) to
/// 8-bit straight RGBA. Images above `max_pixels` pixels are refused. Throws Error(BadInput) whose
/// message starts with `name` for unknown formats, corrupt or truncated data and oversized images.
ImageRgba8 decode_raster_image(const std::string& bytes, const std::string& name, double max_pixels = 1e8);

/// Inflates gzip data (an .svgz file). Throws Error(BadInput) naming `name` for corrupt data or
/// when the result would exceed `max_bytes`.
std::string gunzip(const std::string& bytes, const std::string& name, size_t max_bytes);

}  // namespace aniclipart::imageio
