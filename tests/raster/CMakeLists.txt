aniclipart_add_test(raster_tests
  SOURCES coverage_kernel_test.cpp flatten_test.cpp stroke_outline_test.cpp paint_kernel_test.cpp render_test.cpp rasterize_test.cpp
  DEPS aniclipart::raster)
target_include_directories(raster_tests PRIVATE ${PROJECT_SOURCE_DIR}/src/raster)
