aniclipart_add_test(video_tests
  SOURCES frames_test.cpp palette_test.cpp gif_test.cpp webp_test.cpp mp4_test.cpp png_sequence_test.cpp
          sprite_sheet_test.cpp probe_test.cpp
  DEPS aniclipart::video aniclipart::imageio)
# Test animations are a real clipart rendered by our rasterizer when the svg and raster modules are in
# the build (the video library itself needs neither); otherwise a drawn stand-in.
if(TARGET aniclipart_raster AND TARGET aniclipart_svg)
  target_link_libraries(video_tests PRIVATE aniclipart::raster aniclipart::svg)
  target_compile_definitions(video_tests PRIVATE ANICLIPART_VIDEO_TEST_CLIPART=1)
else()
  target_compile_definitions(video_tests PRIVATE ANICLIPART_VIDEO_TEST_CLIPART=0)
endif()
