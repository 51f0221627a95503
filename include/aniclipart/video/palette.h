// Colour palettes for indexed output (GIF): an exact palette when the frames use few colours,
// otherwise variance-based median cut over a colour histogram; nearest-colour mapping with
// optional dithering.
#pragma once

#include <cstdint>
#include <vector>

#include "aniclipart/video/frames.h"

namespace aniclipart::video {

/// A list of at most 256 opaque colours.
struct Palette {
  std::vector<Rgb8> colors;
  bool exact = false;  ///< true when every input colour is in the palette (no quantization error)
};

/// Counts RGB colours (3 bytes per pixel) with a mask of which pixels count (null: all).
/// The palette: an exact list when at most max_colors distinct colours were seen; otherwise median
/// cut on the 6-bit-per-channel histogram (split the box with the largest squared error along its
/// widest axis, at the cut that minimises the two halves' squared error), refined by a few k-means
/// (Lloyd) iterations over the histogram bins.
class ColorHistogram {
 public:
  ColorHistogram();
  /// Adds `n` pixels of `rgb` (3·n bytes); `mask` (n bytes, nonzero = counted) may be null.
  void add(const uint8_t* rgb, const uint8_t* mask, size_t n);
  /// The palette for everything added: exact if at most `max_colors` distinct colours were seen,
  /// else `max_colors` colours by median cut (1 ≤ max_colors ≤ 256). Empty histogram → one colour.
  Palette palette(int max_colors) const;

 private:
  std::vector<uint64_t> count_;    // 2^18 bins: 6 bits per channel
  std::vector<uint64_t> sum_;      // 3 sums per bin (r, g, b)
  std::vector<uint32_t> distinct_;  // open-addressing set of the distinct colours while ≤ 256 (empty = ~0)
  size_t n_distinct_ = 0;
  bool many_ = false;               // more than 256 distinct colours seen
};

/// How indexed output spreads the quantization error.
enum class Dither {
  None,            ///< nearest colour: banding on gradients
  Ordered,         ///< 8×8 Bayer offsets (same on R, G, B): a fixed pattern, stable from frame to frame,
                   ///< but on median-cut palettes barely more accurate than None
  FloydSteinberg,  ///< error diffusion (serpentine): the most accurate local colour; the pattern may
                   ///< change between frames where the content changes
};

/// Maps RGB pixels (3·w·h bytes) to palette indices (w·h bytes). Pixels whose `mask` byte is 0 get
/// `masked_index` and take no part in error diffusion; mask may be null. Palettes marked exact are
/// never dithered (there is no error to spread).
class PaletteMapper {
 public:
  explicit PaletteMapper(const Palette& palette);
  std::vector<uint8_t> map(const uint8_t* rgb, const uint8_t* mask, int width, int height, Dither dither,
                           uint8_t masked_index);
  /// The index of the palette colour nearest to (r, g, b) (squared Euclidean distance in RGB; on a
  /// tie, the lowest index).
  uint8_t nearest(int r, int g, int b);

 private:
  Palette palette_;
  std::vector<uint32_t> cache_;  // direct-mapped: colour << 8 | index, ~0 = empty
  std::vector<uint8_t> by_red_;  // palette indices sorted by red
};

}  // namespace aniclipart::video
