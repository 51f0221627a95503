# animate: the optimisation loop of `aniclipart animate` (PointMLP, LR schedule, skeleton loss, the loop,
# checkpoints, run folders).
aniclipart_add_module(animate
  SOURCES point_mlp.cpp lr_schedule.cpp skeleton_loss.cpp animate_options.cpp optimize.cpp run.cpp
  PUBLIC_DEPS aniclipart::core aniclipart::anim aniclipart::motion aniclipart::raster aniclipart::guidance
              aniclipart::models aniclipart_torch
  PRIVATE_DEPS aniclipart::rig aniclipart::rig_bitmap aniclipart::svg nlohmann_json::nlohmann_json
  PCH_TORCH)
