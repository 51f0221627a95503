set(_rig_test_sources rig_test.cpp geometry_test.cpp keypoint_files_test.cpp)
set(_rig_test_svg)
if(TARGET aniclipart::svg)
  list(APPEND _rig_test_sources official_formats_test.cpp)
  set(_rig_test_svg aniclipart::svg)
endif()
aniclipart_add_test(rig_tests
  SOURCES ${_rig_test_sources}
  DEPS aniclipart::rig ${_rig_test_svg})
