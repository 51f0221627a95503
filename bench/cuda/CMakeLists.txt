# Standalone build of the CUDA benchmark: the aniclipart tree in TORCH_ONLY mode (LibTorch alone; no
# Debian packages, no tests or Google Benchmark) plus t2v_cuda_bench. Used by bench_t2v.sh:
#   cmake -S bench/cuda -B build-cuda -DANICLIPART_TORCH_ONLY=ON \
#         -DCMAKE_PREFIX_PATH=$(python3 -c 'import torch;print(torch.utils.cmake_prefix_path)')
cmake_minimum_required(VERSION 3.22)
project(aniclipart_t2v_cuda_bench LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(Torch REQUIRED)
# The rasterizer's CUDA kernels: the language is enabled here, in the top directory of this build, so
# that the executables below can link them; dependencies.cmake then finds it enabled.
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/../../cmake)
include(cuda_language)
set(_raster_cuda OFF)
if(TORCH_CUDA_LIBRARIES OR CUDA_FOUND)
  aniclipart_enable_cuda(ON)
  set(_raster_cuda ${ANICLIPART_CUDA_COMPILER_FOUND})
endif()
# bench_t2v.sh reads this from CMakeCache.txt to know whether animation_core_cuda exists.
set(ANICLIPART_BENCH_CUDA_KERNELS ${_raster_cuda} CACHE INTERNAL "the CUDA kernels are part of this build")
set(ANICLIPART_TORCH_ONLY ON CACHE BOOL "LibTorch-only build" FORCE)
set(ANICLIPART_BUILD_TESTS OFF CACHE BOOL "" FORCE)
set(ANICLIPART_BUILD_BENCH OFF CACHE BOOL "" FORCE)
add_subdirectory(${CMAKE_CURRENT_SOURCE_DIR}/../.. aniclipart)

add_executable(t2v_cuda_bench t2v_cuda_bench.cpp)
target_link_libraries(t2v_cuda_bench PRIVATE aniclipart::models)
if(TORCH_CUDA_LIBRARIES)
  target_compile_definitions(t2v_cuda_bench PRIVATE T2V_BENCH_CUDA=1)
endif()
# The SDS-step mode (guidance::VideoSDS, the animate loop's loss) when the guidance module is part of the tree.
if(TARGET aniclipart_guidance)
  target_link_libraries(t2v_cuda_bench PRIVATE aniclipart::guidance)
  target_compile_definitions(t2v_cuda_bench PRIVATE T2V_BENCH_SDS=1)
endif()

# The animation core on CUDA (rasterizer, ARAP): CPU-vs-CUDA checks and timings (uses the tests'
# hand-made scene and the official man_dance ARAP mesh in tests/deform/data).
if(_raster_cuda)
  add_executable(animation_core_cuda animation_core_cuda.cpp)
  find_package(CUDAToolkit REQUIRED)  # its headers: the program reads LibTorch's CUDA memory statistics
  target_link_libraries(animation_core_cuda PRIVATE aniclipart::raster aniclipart::deform CUDA::cudart)
  target_include_directories(animation_core_cuda PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../../tests)
  target_compile_definitions(animation_core_cuda PRIVATE
    ANICLIPART_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../.." ANICLIPART_SHARED_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../../shared")
endif()
