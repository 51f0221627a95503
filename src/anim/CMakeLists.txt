# anim_core: the animation file (anim.json), the rigged clipart, baking (playback on plain arrays
# with the Eigen deformers) and the export to every output format (through the video and
# vector_anim modules). No LibTorch: the `aniclipart export` binary is this.
aniclipart_add_module(anim_core
  SOURCES animation.cpp rigged.cpp baked.cpp export_animation.cpp
  PUBLIC_DEPS aniclipart::core aniclipart::svg aniclipart::rig aniclipart::motion_core aniclipart::imageio
  PRIVATE_DEPS aniclipart::deform_core aniclipart::deform_cpu aniclipart::raster_core aniclipart::video
               aniclipart::vector_anim nlohmann_json::nlohmann_json)
# anim: the differentiable deformer (the optimisation drives it) and playback as tensors.
aniclipart_add_module(anim
  SOURCES deformer.cpp animation_tensors.cpp playback.cpp
  PUBLIC_DEPS aniclipart::anim_core aniclipart::core aniclipart::svg aniclipart::rig aniclipart::rig_bitmap
              aniclipart::motion aniclipart::deform aniclipart::raster aniclipart::imageio aniclipart_torch
  PCH_TORCH)
