// Reading animations back (GIF, MP4 and other libavformat formats, animated WebP through libwebp's
// demuxer): stream facts and decoded frames, for tests and for users who check an export.
#pragma once

#include <string>
#include <vector>

#include "aniclipart/imageio/png.h"

namespace aniclipart::video {

/// What a decoded animation contains.
struct VideoInfo {
  int width = 0, height = 0;            ///< coded frame size in pixels
  int frame_count = 0;                  ///< frames actually decoded (not the container's estimate)
  std::vector<double> timestamps;       ///< presentation time of each frame, seconds, from the first frame
  std::vector<double> durations;        ///< how long each frame shows, seconds
  std::string codec;                    ///< "gif", "h264", "webp", … (libavcodec's short name)
  std::string pixel_format;             ///< "bgra", "yuv420p", "rgba" (webp), …
  bool has_alpha = false;               ///< some decoded pixel has alpha < 255
  int loop = -1;                        ///< WebP: plays (0 = forever); other formats: −1 (not read)
  double duration() const;              ///< sum of durations, seconds
};

/// Decodes the whole file and reports it. Throws Error(BadInput) naming `path` when it is missing,
/// not a video/animation, or has no video stream.
VideoInfo probe_video(const std::string& path);

/// Decodes every frame to straight 8-bit RGBA at the coded size (YUV converted with the stream's own
/// matrix and range). Same errors as probe_video.
std::vector<imageio::ImageRgba8> decode_frames(const std::string& path);

/// Both at once (one decoding pass).
struct DecodedVideo {
  VideoInfo info;
  std::vector<imageio::ImageRgba8> frames;
};
DecodedVideo decode_video(const std::string& path);

}  // namespace aniclipart::video
