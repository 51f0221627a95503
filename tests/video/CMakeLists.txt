# Unit tests of every writer and the prober, on drawn frames (no LibTorch: quick to start).
aniclipart_add_test(video_tests
  SOURCES frames_test.cpp palette_test.cpp gif_test.cpp webp_test.cpp mp4_test.cpp png_sequence_test.cpp
          sprite_sheet_test.cpp probe_test.cpp
  DEPS aniclipart::video aniclipart::imageio)
target_compile_definitions(video_tests PRIVATE ANICLIPART_VIDEO_TEST_CLIPART=0)

# Every format on a real clipart rendered by our rasterizer (needs the svg and raster modules; the
# video library itself needs neither).
if(TARGET aniclipart_raster AND TARGET aniclipart_svg)
  aniclipart_add_test(video_clipart_tests
    SOURCES clipart_export_test.cpp
    DEPS aniclipart::video aniclipart::imageio aniclipart::raster aniclipart::svg)
  target_compile_definitions(video_clipart_tests PRIVATE ANICLIPART_VIDEO_TEST_CLIPART=1)
endif()
