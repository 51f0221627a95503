// SVG import: an SVG 1.1/2 document (static subset) to an svg::Scene of cubic Bézier paths in
// canvas pixels (the document's natural size, as rsvg-convert 2.54 renders it; see docs/svg.md).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "aniclipart/svg/scene.h"

namespace aniclipart::svg {

/// Limits that keep hostile or broken input from exhausting the stack, memory or time.
struct ReadOptions {
  int max_depth = 512;                 ///< element nesting, counting <use> expansion levels
  size_t max_elements = 250000;        ///< elements visited, counting each <use> instance again
  size_t max_points = 20000000;        ///< Bézier points in the whole scene
  double max_coordinate = 1e9;         ///< largest |canvas coordinate| accepted, pixels
  double max_document_size = 1e6;      ///< largest natural width or height accepted, pixels
  double max_image_pixels = 2.5e7;     ///< largest picture an <image> may decode to, pixels
  int max_image_nesting = 8;           ///< SVG documents shown by <image> inside one another
  /// Where relative <image> references are looked up: the document's folder (read_svg_file sets
  /// it; "" for a string means the current directory). External files are read only from disk
  /// (no network); a missing or unreadable one draws nothing and warns.
  std::string resource_dir;
  /// False for a document embedded in a data: URI (it has no location; like resvg, its own
  /// references to files are not followed).
  bool allow_external_files = true;
  /// Set by the reader for SVG documents shown by <image>: the files above this one (cycle guard).
  std::vector<std::string> documents_above;
};

/// Reads the SVG file at `path` (plain or gzip-compressed .svgz). Throws Error(BadInput) naming the file when it is missing,
/// unreadable, not XML, not an <svg> document, has no size (zero width/height, empty viewBox, or
/// no size and no content), contains numbers out of range, or exceeds `options`' limits
/// (nesting, <use> expansion or cycles, point count). Unsupported features never throw: each
/// kind gets one line in Scene::warnings with its occurrence count.
Scene read_svg_file(const std::string& path, const ReadOptions& options = {});

/// Same as read_svg_file() on an in-memory document; `name_for_errors` prefixes error messages.
Scene read_svg_string(const std::string& text, const std::string& name_for_errors,
                      const ReadOptions& options = {});

}  // namespace aniclipart::svg
