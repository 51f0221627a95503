# Tests of the vector outputs. The validation tests run the Lottie specification's validator (node
# + npm @lottie-animation-community/lottie-specs, skipped when absent), render with rlottie and
# screenshot with headless Chromium (one browser run per test).
aniclipart_add_test(vector_anim_tests
  SOURCES
    vector_animation_test.cpp
    frame_values_test.cpp
    animated_svg_test.cpp
    lottie_test.cpp
    html_preview_test.cpp
  DEPS aniclipart::vector_anim aniclipart::raster aniclipart::imageio aniclipart::svg
       nlohmann_json::nlohmann_json pugixml::pugixml PkgConfig::ANICLIPART_RLOTTIE PkgConfig::ANICLIPART_LIBZIP)
target_include_directories(vector_anim_tests PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/tests)
