# video: raster animation outputs (GIF, animated WebP, MP4 H.264, PNG sequences, sprite sheets) and a
# decoder/prober to read them back. No LibTorch: frames come in as 8-bit RGBA (imageio::ImageRgba8).
aniclipart_add_module(video
  SOURCES
    frames.cpp
    palette.cpp
    gif.cpp
    webp.cpp
    mp4.cpp
    png_sequence.cpp
    sprite_sheet.cpp
    probe.cpp
  PUBLIC_DEPS aniclipart::core aniclipart::imageio
  PRIVATE_DEPS PkgConfig::ANICLIPART_GIF PkgConfig::ANICLIPART_WEBP PkgConfig::ANICLIPART_LIBAV
               nlohmann_json::nlohmann_json)
