# deform: ARAP (Igarashi two-step), LBS baseline, barycentric warp. LibTorch only (no Eigen), so it
# builds on a GPU machine; the rig.json reader needs nlohmann-json and is added only when it is found.
set(deform_sources arap_precompute.cpp arap_solve.cpp arap_layers.cpp mesh_topology.cpp lbs.cpp warp.cpp warp_scene.cpp)
aniclipart_add_module(deform
  SOURCES ${deform_sources}
  PUBLIC_DEPS aniclipart::core aniclipart_torch
  PCH_TORCH)
