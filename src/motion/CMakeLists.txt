# motion_core: loop schedules and Bézier sampling on plain arrays (no LibTorch: playback and export).
aniclipart_add_module(motion_core
  SOURCES loop_schedule.cpp bezier_points.cpp
  PUBLIC_DEPS aniclipart::core)
# motion: trajectories as tensors (initialisation, sampling, the schedule applied to tensors).
aniclipart_add_module(motion
  SOURCES bezier.cpp trajectories.cpp schedule_tensors.cpp
  PUBLIC_DEPS aniclipart::core aniclipart::motion_core aniclipart_torch
  PCH_TORCH)
