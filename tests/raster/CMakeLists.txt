aniclipart_add_test(raster_tests
  SOURCES coverage_kernel_test.cpp flatten_test.cpp stroke_outline_test.cpp paint_kernel_test.cpp render_test.cpp
          rasterize_test.cpp rasterize_device_test.cpp warp_texture_test.cpp warp_texture_device_test.cpp
          filters_test.cpp
  DEPS aniclipart::raster)
target_include_directories(raster_tests PRIVATE ${PROJECT_SOURCE_DIR}/src/raster)

# Agreement with librsvg needs the SVG parser and PNG I/O.
if(TARGET aniclipart_svg AND TARGET aniclipart_imageio)
  aniclipart_add_test(raster_rsvg_tests
    SOURCES rsvg_agreement_test.cpp conformance_test.cpp rasterize_device_clipart_test.cpp
    DEPS aniclipart::raster aniclipart::svg aniclipart::imageio)
  target_include_directories(raster_rsvg_tests PRIVATE ${PROJECT_SOURCE_DIR}/src/raster)
endif()

# resvg's conformance suite: ~900 cases in one process (one CTest entry, not one per case, so the
# suite costs one LibTorch start-up).
if(TARGET aniclipart_svg AND TARGET aniclipart_imageio)
  add_executable(raster_resvg_suite_tests resvg_suite_test.cpp)
  target_link_libraries(raster_resvg_suite_tests PRIVATE aniclipart::raster aniclipart::svg aniclipart::imageio
                        aniclipart_test_support GTest::gtest GTest::gtest_main)
  target_compile_definitions(raster_resvg_suite_tests PRIVATE
    ANICLIPART_SOURCE_DIR="${PROJECT_SOURCE_DIR}" ANICLIPART_SHARED_DIR="${ANICLIPART_SHARED_DIR}")
  add_test(NAME raster_resvg_suite_tests COMMAND raster_resvg_suite_tests --gtest_brief=1)
  set_tests_properties(raster_resvg_suite_tests PROPERTIES LABELS "fast;resvg")
endif()
