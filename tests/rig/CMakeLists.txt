set(_rig_test_sources rig_test.cpp geometry_test.cpp keypoint_files_test.cpp)
set(_rig_test_svg)
if(TARGET aniclipart::svg)
  list(APPEND _rig_test_sources official_formats_test.cpp corpus_test.cpp)
  set(_rig_test_svg aniclipart::svg)
endif()
aniclipart_add_test(rig_tests
  SOURCES ${_rig_test_sources}
  DEPS aniclipart::rig ${_rig_test_svg})
if(TARGET aniclipart::svg)
  # 200 openclipart people/animals + 200 twemoji files: minutes, so labelled slow.
  aniclipart_add_test(rig_corpus_tests
    SOURCES corpus_test.cpp
    DEPS aniclipart::rig aniclipart::svg
    LABELS slow)
  target_compile_definitions(rig_corpus_tests PRIVATE ANICLIPART_RIG_FULL_CORPUS)
endif()
