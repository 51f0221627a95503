aniclipart_add_test(eval_tests
  SOURCES motion_metrics_test.cpp clip_scores_test.cpp
  DEPS aniclipart::eval)
