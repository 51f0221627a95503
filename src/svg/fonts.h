// System fonts for <text>: fontconfig matching, HarfBuzz shaping, FreeType outlines. Internal to
// the svg module (text is turned into outlines at import).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "aniclipart/svg/scene.h"

namespace aniclipart::svg::detail {

/// One shaped glyph: its id and position, in font units (y up), relative to the run's start.
struct ShapedGlyph {
  unsigned glyph = 0;
  unsigned cluster = 0;  ///< byte offset of its first character in the run's UTF-8 text
  double x_advance = 0, y_advance = 0, x_offset = 0, y_offset = 0;
};

/// A font face of the system, opened with FreeType and HarfBuzz.
class FontFace {
 public:
  ~FontFace();
  FontFace(const FontFace&) = delete;
  FontFace& operator=(const FontFace&) = delete;

  double units_per_em() const { return units_per_em_; }
  const std::string& file() const { return file_; }
  /// Shapes UTF-8 text left to right (HarfBuzz, default features: kerning, ligatures).
  std::vector<ShapedGlyph> shape(const std::string& utf8) const;
  /// The glyph's outline in font units (y up): closed cubic contours (quadratics raised exactly).
  std::vector<Contour> outline(unsigned glyph) const;

 private:
  friend class FontLibrary;
  FontFace() = default;
  struct Impl;
  std::unique_ptr<Impl> impl_;
  double units_per_em_ = 1000;
  std::string file_;
};

/// Matches font requests to the system's fonts (fontconfig), keeping every face it opened.
class FontLibrary {
 public:
  FontLibrary();
  ~FontLibrary();
  FontLibrary(const FontLibrary&) = delete;
  FontLibrary& operator=(const FontLibrary&) = delete;

  /// The process-wide library (fontconfig's configuration is loaded once: ~50 ms).
  static FontLibrary& shared();

  /// The best system face for a CSS font-family list (generic names sans-serif, serif,
  /// monospace, cursive, fantasy), weight (100–900) and italic; nullptr when the system has no
  /// font at all. Faces live as long as the library.
  const FontFace* match(const std::string& families, int weight, bool italic);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace aniclipart::svg::detail
