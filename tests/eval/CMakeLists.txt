aniclipart_add_test(eval_tests
  SOURCES motion_metrics_test.cpp
  DEPS aniclipart::eval)
