// PNG frame sequences.
#pragma once

#include <string>
#include <vector>

#include "aniclipart/imageio/png.h"

namespace aniclipart::video {

/// Writes one RGBA PNG per frame, each atomically. `dir_or_pattern` is either a printf pattern with
/// exactly one integer conversion (`out_%04d.png`, `%d` or `%0Nd`; `%%` is a literal %), expanded
/// with the frame index from 0, or a directory (created if missing, parent must exist) that receives
/// frame_0000.png, frame_0001.png, …. Returns the paths written, in frame order. Throws
/// Error(Usage) for no frames, mixed sizes or a bad pattern; Error(BadInput) naming the file or
/// directory that cannot be written.
std::vector<std::string> write_png_sequence(const std::string& dir_or_pattern,
                                            const std::vector<imageio::ImageRgba8>& frames);

}  // namespace aniclipart::video
