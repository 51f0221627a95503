# deform_core: the ARAP and harmonic-weight systems, the topology they need and the scene / point
# warp on plain arrays — plain C++ (no LibTorch, no Eigen), shared by both solvers below.
aniclipart_add_module(deform_core
  SOURCES mesh_topology.cpp deform_systems.cpp scene_points.cpp
  PUBLIC_DEPS aniclipart::core)
# deform: ARAP (Igarashi two-step), LBS baseline, barycentric warp as tensors: differentiable, CPU
# or CUDA. LibTorch only (no Eigen), so it builds on a GPU machine.
aniclipart_add_module(deform
  SOURCES arap_precompute.cpp arap_solve.cpp arap_layers.cpp lbs.cpp warp.cpp warp_scene.cpp
  PUBLIC_DEPS aniclipart::core aniclipart::deform_core aniclipart_torch
  PCH_TORCH)
# deform_cpu: the same systems factored with Eigen for playback without LibTorch (export).
find_package(Eigen3 QUIET NO_MODULE)
if(TARGET Eigen3::Eigen)
  aniclipart_add_module(deform_cpu
    SOURCES deform_cpu.cpp
    PUBLIC_DEPS aniclipart::core
    PRIVATE_DEPS aniclipart::deform_core Eigen3::Eigen)
endif()
