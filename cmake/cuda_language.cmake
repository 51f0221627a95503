# aniclipart_enable_cuda(<gpu_build>): enables the CUDA language (C++17) when a CUDA compiler is
# found, and sets ANICLIPART_CUDA_COMPILER_FOUND to ON or OFF. Architectures, unless the
# caller set CMAKE_CUDA_ARCHITECTURES: the build machine's GPU (`native`) when <gpu_build> is true,
# nvidia-smi is there and CMake ≥ 3.24; otherwise 80 and 90 (A100, H100).
# Call it in the top directory of a build (enable_language's rule).
macro(aniclipart_enable_cuda gpu_build)
  include(CheckLanguage)
  check_language(CUDA)
  set(ANICLIPART_CUDA_COMPILER_FOUND OFF)
  if(CMAKE_CUDA_COMPILER)
    if(NOT DEFINED CMAKE_CUDA_ARCHITECTURES)
      find_program(ANICLIPART_NVIDIA_SMI nvidia-smi)
      if(${gpu_build} AND ANICLIPART_NVIDIA_SMI AND CMAKE_VERSION VERSION_GREATER_EQUAL 3.24)
        set(CMAKE_CUDA_ARCHITECTURES native)
      else()
        set(CMAKE_CUDA_ARCHITECTURES 80 90)
      endif()
    endif()
    enable_language(CUDA)
    set(CMAKE_CUDA_STANDARD 17)
    set(CMAKE_CUDA_STANDARD_REQUIRED ON)
    set(ANICLIPART_CUDA_COMPILER_FOUND ON)
  endif()
endmacro()
