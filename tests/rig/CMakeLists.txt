set(_rig_test_svg)
if(TARGET aniclipart::svg)
  set(_rig_test_svg aniclipart::svg)
endif()
aniclipart_add_test(rig_tests
  SOURCES rig_test.cpp
  DEPS aniclipart::rig ${_rig_test_svg})
