aniclipart_add_test(anim_tests
  SOURCES deformer_test.cpp animation_test.cpp playback_test.cpp baked_test.cpp
  DEPS aniclipart::anim)
