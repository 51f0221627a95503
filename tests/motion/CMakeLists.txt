aniclipart_add_test(motion_tests
  SOURCES bezier_test.cpp trajectories_test.cpp loop_schedule_test.cpp
  DEPS aniclipart::motion)
