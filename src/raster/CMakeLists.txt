# The CPU kernels and the plain renderer, without LibTorch (the fast-starting CLI commands use it).
aniclipart_add_module(raster_core
  SOURCES
    parallel.cpp
    flatten.cpp
    stroke_outline.cpp
    paint_kernel.cpp
    layer_geometry.cpp
    layout.cpp
    rasterize_cpu.cpp
    render_rgba.cpp
    filters.cpp
    warp_texture_cpu.cpp
    warp_texture_rgba.cpp
  PUBLIC_DEPS aniclipart::core)

# The tensor side: autograd, batches of frames, the device kernels, the textured-mesh warp.
aniclipart_add_module(raster
  SOURCES
    render.cpp
    rasterize_emulated.cpp
    warp_texture_emulated.cpp
    rasterize.cpp
    rasterize_filtered.cpp
    warp_texture.cpp
  PUBLIC_DEPS aniclipart::core aniclipart::raster_core aniclipart_torch
  PCH_TORCH)

# The device kernels (device_kernels.h) on CUDA: cuda_backend.cu needs no LibTorch, so it is its own
# library (no LibTorch precompiled header for nvcc); rasterize_cuda.cpp is the LibTorch side.
if(ANICLIPART_WITH_CUDA OR ANICLIPART_CUDA_CHECK_ONLY)
  set(_cuda_flags --expt-relaxed-constexpr -Xcompiler=-Wall)
  # The host side must use LibTorch's C++ ABI (pip wheels may use the pre-C++11 std::string).
  string(REGEX MATCH "-D_GLIBCXX_USE_CXX11_ABI=[01]" _torch_abi "${TORCH_CXX_FLAGS}")
  if(_torch_abi)
    list(APPEND _cuda_flags ${_torch_abi})
  endif()
  if(ANICLIPART_WITH_CUDA)
    add_library(aniclipart_raster_cuda STATIC cuda_backend.cu)
  else()
    # Compile check only (no CUDA LibTorch to link against): the objects are built, never linked.
    add_library(aniclipart_raster_cuda OBJECT cuda_backend.cu rasterize_cuda.cpp rasterize.cpp
                warp_texture_cuda.cpp warp_texture.cpp)
    target_compile_definitions(aniclipart_raster_cuda PRIVATE ANICLIPART_WITH_CUDA C10_CUDA_NO_CMAKE_CONFIGURE_FILE)
    target_include_directories(aniclipart_raster_cuda PRIVATE ${CUDAToolkit_INCLUDE_DIRS})
    target_link_libraries(aniclipart_raster_cuda PRIVATE aniclipart_torch)
  endif()
  target_include_directories(aniclipart_raster_cuda PRIVATE ${PROJECT_SOURCE_DIR}/include ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(aniclipart_raster_cuda PRIVATE $<$<COMPILE_LANGUAGE:CUDA>:${_cuda_flags}>)
  set_target_properties(aniclipart_raster_cuda PROPERTIES CUDA_SEPARABLE_COMPILATION OFF
                                                          POSITION_INDEPENDENT_CODE ON)
endif()
if(ANICLIPART_WITH_CUDA)
  target_sources(aniclipart_raster PRIVATE rasterize_cuda.cpp warp_texture_cuda.cpp)
  target_compile_definitions(aniclipart_raster PUBLIC ANICLIPART_WITH_CUDA)
  target_link_libraries(aniclipart_raster PRIVATE aniclipart_raster_cuda CUDA::cudart)
endif()
