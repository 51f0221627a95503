# anim: the animation file (anim.json), the rig deformer, playback (frames, scenes), and the export
# of an animation to every output format (through the video and vector_anim modules).
aniclipart_add_module(anim
  SOURCES rigged.cpp deformer.cpp animation.cpp playback.cpp export_animation.cpp
  PUBLIC_DEPS aniclipart::core aniclipart::svg aniclipart::rig aniclipart::rig_bitmap aniclipart::motion aniclipart::deform
              aniclipart::raster aniclipart::imageio aniclipart_torch
  PRIVATE_DEPS aniclipart::video aniclipart::vector_anim nlohmann_json::nlohmann_json
  PCH_TORCH)
