# eval: the paper's evaluation — vector motion metrics, and the CLIP / X-CLIP scores.
aniclipart_add_module(eval
  SOURCES motion_metrics.cpp animation_metrics.cpp clip_scores.cpp
  PUBLIC_DEPS aniclipart::core aniclipart::anim aniclipart::models aniclipart::imageio aniclipart_torch
  PRIVATE_DEPS aniclipart::guidance
  PCH_TORCH)
