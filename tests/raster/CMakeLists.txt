aniclipart_add_test(raster_tests
  SOURCES coverage_kernel_test.cpp flatten_test.cpp stroke_outline_test.cpp paint_kernel_test.cpp render_test.cpp
          rasterize_test.cpp rasterize_device_test.cpp warp_texture_test.cpp warp_texture_device_test.cpp
  DEPS aniclipart::raster)
target_include_directories(raster_tests PRIVATE ${PROJECT_SOURCE_DIR}/src/raster)

# Agreement with librsvg needs the SVG parser and PNG I/O.
if(TARGET aniclipart_svg AND TARGET aniclipart_imageio)
  aniclipart_add_test(raster_rsvg_tests
    SOURCES rsvg_agreement_test.cpp conformance_test.cpp rasterize_device_clipart_test.cpp
    DEPS aniclipart::raster aniclipart::svg aniclipart::imageio)
  target_include_directories(raster_rsvg_tests PRIVATE ${PROJECT_SOURCE_DIR}/src/raster)
endif()
