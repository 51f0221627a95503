# eval: the paper's evaluation — vector motion metrics, and the CLIP / X-CLIP scores.
aniclipart_add_module(eval
  SOURCES motion_metrics.cpp animation_metrics.cpp
  PUBLIC_DEPS aniclipart::core aniclipart::anim aniclipart_torch
  PCH_TORCH)
