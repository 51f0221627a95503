// Sprite sheets: all frames in one PNG grid plus a JSON description (for games and CSS sprites).
#pragma once

#include <string>
#include <vector>

#include "aniclipart/imageio/png.h"

namespace aniclipart::video {

struct SpriteSheetOptions {
  int columns = 0;     ///< frames per row; 0 = ceil(sqrt(#frames))
  int padding = 0;     ///< transparent pixels between cells and around the sheet
  double fps = 8;      ///< written to the JSON (frame durations in ms)
  bool write_json = true;  ///< also write <path without .png>.json
};

/// Packs `frames` row by row into one RGBA PNG at `path_png` (atomically): cell (col, row) of frame i
/// = (i mod columns, i div columns) at x = padding + col·(w + padding), y likewise; the empty cells of
/// the last row stay transparent. Returns the sheet's description as JSON text (TexturePacker/Phaser
/// "JSON hash" layout: frames.frame_0000.frame {x, y, w, h}, duration in ms; meta {image, size, fps,
/// frame_count, columns, padding}); with write_json it is also written, atomically, next to the PNG
/// (same name, .json instead of .png). Throws Error(Usage) for no frames, mixed sizes, columns < 0,
/// padding < 0, fps ≤ 0, a sheet over 32767 pixels per side; Error(BadInput) naming the file that
/// cannot be written.
std::string write_sprite_sheet(const std::string& path_png, const std::vector<imageio::ImageRgba8>& frames,
                               const SpriteSheetOptions& options);

}  // namespace aniclipart::video
