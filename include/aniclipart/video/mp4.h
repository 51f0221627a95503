// MP4 (H.264, yuv420p) output through libavformat/libavcodec and libx264.
#pragma once

#include <string>
#include <vector>

#include "aniclipart/imageio/png.h"
#include "aniclipart/video/frames.h"

namespace aniclipart::video {

struct Mp4Options {
  double fps = 24;                 ///< frames per second (> 0); the stream's time base is 1/fps (as a fraction)
  int crf = 18;                    ///< x264 constant rate factor, 0 (lossless luma) – 51; 18 ≈ visually lossless
  std::string preset = "medium";   ///< x264 preset: ultrafast … veryslow
  Rgb8 background{255, 255, 255};  ///< H.264 yuv420p has no alpha: frames are composited over this
  int keyframe_interval = 0;       ///< frames between keyframes; 0 = 2 seconds' worth (scrubbing)
};

/// Writes `frames` (straight RGBA, all the same size) as H.264 (x264 picks the profile: High; crf 0
/// is lossless High 4:4:4 Predictive, which few players decode), yuv420p (BT.709, limited
/// range) in an MP4 with the moov atom first (+faststart, so browsers can start playing at once), at
/// `path`, atomically. Odd sizes are padded to even by one column on the right and/or one row at the
/// bottom, filled with `background` (no scaling). Throws Error(Usage) for no frames, mixed sizes,
/// fps ≤ 0, crf outside 0–51, an unknown preset; Error(BadInput) naming `path` if it cannot be
/// written; Error(Internal) if libavcodec has no libx264.
void write_mp4(const std::string& path, const std::vector<imageio::ImageRgba8>& frames, const Mp4Options& options);

}  // namespace aniclipart::video
