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
               nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})

# The MP4 encoder (FFmpeg) as a plugin that write_mp4 opens on first use: binaries that never write
# MP4 (export to SVG, GIF, WebP, …) do not load FFmpeg's ~120 shared libraries. Only its entry point
# is exported; the static code it links (core, the frame helpers) is its own copy (hidden).
add_library(aniclipart_mp4 MODULE mp4_encoder.cpp frames.cpp)
target_include_directories(aniclipart_mp4 PRIVATE ${PROJECT_SOURCE_DIR}/include ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(aniclipart_mp4 PRIVATE aniclipart::core aniclipart::imageio
                      PkgConfig::ANICLIPART_LIBAV)
target_compile_options(aniclipart_mp4 PRIVATE -Wall -Wextra -Wno-unused-parameter)
target_link_options(aniclipart_mp4 PRIVATE -Wl,--exclude-libs,ALL -Wl,-Bsymbolic -Wl,--no-undefined)
set_target_properties(aniclipart_mp4 PROPERTIES PREFIX "lib" OUTPUT_NAME aniclipart_mp4 CXX_VISIBILITY_PRESET hidden
                                                VISIBILITY_INLINES_HIDDEN ON)
include(GNUInstallDirs)
install(TARGETS aniclipart_mp4 LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/aniclipart)
target_compile_definitions(aniclipart_video PRIVATE
  ANICLIPART_MP4_PLUGIN_BUILT="$<TARGET_FILE:aniclipart_mp4>"
  ANICLIPART_MP4_PLUGIN_INSTALLED="${CMAKE_INSTALL_FULL_LIBDIR}/aniclipart/libaniclipart_mp4.so")
# Whatever links video can write MP4: building it builds the plugin.
add_dependencies(aniclipart_video aniclipart_mp4)
