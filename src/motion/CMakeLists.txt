aniclipart_add_module(motion
  SOURCES bezier.cpp trajectories.cpp loop_schedule.cpp
  PUBLIC_DEPS aniclipart::core aniclipart_torch
  PCH_TORCH)
