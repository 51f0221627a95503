// Internal: the interface between video::write_mp4 (mp4.cpp, linked into every binary) and the MP4
// encoder plugin libaniclipart_mp4.so (mp4_encoder.cpp, FFmpeg), which write_mp4 opens on first use.
// Both sides are built by this project with one compiler, so C++ types cross by pointer and the
// plugin's aniclipart::Error exceptions reach the caller.
#pragma once

#include <string>
#include <vector>

#include "aniclipart/core/error.h"
#include "aniclipart/imageio/png.h"
#include "aniclipart/video/frames.h"
#include "aniclipart/video/mp4.h"

/// Encodes `frames` (checked: non-empty, one size) with `options` (checked) as H.264 MP4 into the
/// file `tmp`; errors about the file name `path`. Throws aniclipart::Error.
extern "C" void aniclipart_encode_mp4(const char* path, const char* tmp,
                                      const std::vector<aniclipart::imageio::ImageRgba8>* frames,
                                      const aniclipart::video::Mp4Options* options);

namespace aniclipart::video::detail {

/// The plugin's file name.
inline constexpr const char* kMp4PluginName = "libaniclipart_mp4.so";

}  // namespace aniclipart::video::detail
