find_package(ZLIB REQUIRED)
set(deform_test_sources arap_test.cpp arap_reference_test.cpp lbs_test.cpp warp_test.cpp)
aniclipart_add_test(deform_tests SOURCES ${deform_test_sources} DEPS aniclipart::deform ZLIB::ZLIB)
target_include_directories(deform_tests PRIVATE ${PROJECT_SOURCE_DIR}/src/deform)
