# Every third-party dependency, found once. Debian 12 packages (scripts/setup.sh installs them).
find_package(Threads REQUIRED)

# LibTorch: Debian's libtorch-dev, or the one inside a pip-installed PyTorch (GPU machine):
# pass -DCMAKE_PREFIX_PATH=$(python3 -c 'import torch;print(torch.utils.cmake_prefix_path)').
find_package(Torch REQUIRED)
if(NOT TARGET aniclipart_torch)
  add_library(aniclipart_torch INTERFACE)
  target_link_libraries(aniclipart_torch INTERFACE ${TORCH_LIBRARIES})
  target_include_directories(aniclipart_torch INTERFACE ${TORCH_INCLUDE_DIRS})
  # LibTorch's own flags (e.g. -D_GLIBCXX_USE_CXX11_ABI) must reach everything that includes it.
  separate_arguments(_torch_flags UNIX_COMMAND "${TORCH_CXX_FLAGS}")
  target_compile_options(aniclipart_torch INTERFACE ${_torch_flags})
endif()
if(TORCH_CUDA_LIBRARIES OR CUDA_FOUND)
  set(ANICLIPART_HAVE_CUDA ON)
else()
  set(ANICLIPART_HAVE_CUDA OFF)
endif()

# CUDA kernels (the rasterizer's): built when LibTorch has CUDA and a CUDA compiler is found
# (ANICLIPART_WITH_CUDA). Without a CUDA LibTorch but with nvcc, the device code is still compiled
# (not linked) as a check, so a break in it shows on machines without a GPU.
option(ANICLIPART_CUDA "Build the CUDA kernels when LibTorch has CUDA and nvcc is found" ON)
option(ANICLIPART_CUDA_COMPILE_CHECK "Without a CUDA LibTorch, still compile the CUDA kernels when nvcc is found" ON)
set(ANICLIPART_WITH_CUDA OFF)
set(ANICLIPART_CUDA_CHECK_ONLY OFF)
if(ANICLIPART_CUDA AND (ANICLIPART_HAVE_CUDA OR ANICLIPART_CUDA_COMPILE_CHECK))
  include(cuda_language)
  aniclipart_enable_cuda(ANICLIPART_HAVE_CUDA)
  if(ANICLIPART_CUDA_COMPILER_FOUND)
    find_package(CUDAToolkit REQUIRED)
    if(ANICLIPART_HAVE_CUDA)
      set(ANICLIPART_WITH_CUDA ON)
    else()
      set(ANICLIPART_CUDA_CHECK_ONLY ON)
    endif()
  endif()
endif()
message(STATUS "aniclipart: CUDA kernels ${ANICLIPART_WITH_CUDA} (compile check only: ${ANICLIPART_CUDA_CHECK_ONLY})")

# One precompiled header for the LibTorch-heavy targets (ATen is most of the compile time).
add_library(aniclipart_torch_pch STATIC ${PROJECT_SOURCE_DIR}/cmake/pch_stub.cpp)
target_link_libraries(aniclipart_torch_pch PUBLIC aniclipart_torch)
if(ANICLIPART_USE_PCH)
  target_precompile_headers(aniclipart_torch_pch PRIVATE <ATen/ATen.h> <torch/csrc/autograd/custom_function.h> <vector> <string>)
  # ccache caches compilations that use a GCC precompiled header only with -fpch-preprocess (and
  # CCACHE_SLOPPINESS=pch_defines,time_macros, set by scripts/build.sh).
  if(CCACHE_PROGRAM AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(aniclipart_torch_pch PUBLIC -fpch-preprocess)
  endif()
endif()

if(NOT ANICLIPART_TORCH_ONLY)
  find_package(PkgConfig REQUIRED)
  find_package(pugixml REQUIRED)
  find_package(nlohmann_json 3 REQUIRED)
  find_package(CLI11 CONFIG REQUIRED)
  find_package(PNG REQUIRED)
  find_package(ZLIB REQUIRED)
  # Pictures inside SVG <image> (module imageio): JPEG, GIF and WebP decoders (giflib and libwebp
  # also encode the animations of module video).
  pkg_check_modules(ANICLIPART_GIF REQUIRED IMPORTED_TARGET libgif)
  pkg_check_modules(ANICLIPART_JPEG REQUIRED IMPORTED_TARGET libjpeg)
  pkg_check_modules(ANICLIPART_WEBP_DECODE REQUIRED IMPORTED_TARGET libwebp)
  # <text> to outlines (module svg): fontconfig picks the font, HarfBuzz shapes, FreeType outlines.
  pkg_check_modules(ANICLIPART_FONTS REQUIRED IMPORTED_TARGET freetype2 harfbuzz fontconfig)
  # Vector animation outputs (module vector_anim): libzip writes .lottie (dotLottie) archives;
  # rlottie renders our Lottie files in its tests.
  pkg_check_modules(ANICLIPART_LIBZIP REQUIRED IMPORTED_TARGET libzip)
  pkg_check_modules(ANICLIPART_RLOTTIE REQUIRED IMPORTED_TARGET rlottie)
  # Raster animation outputs (module video): giflib, libwebp with its mux/demux parts (animated
  # WebP), FFmpeg's libav* (H.264 through libx264, decoding for probe_video).
  pkg_check_modules(ANICLIPART_WEBP REQUIRED IMPORTED_TARGET libwebp libwebpmux libwebpdemux)
  pkg_check_modules(ANICLIPART_LIBAV REQUIRED IMPORTED_TARGET libavformat libavcodec libswscale libavutil)
endif()

if(ANICLIPART_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()
if(ANICLIPART_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()

set(ANICLIPART_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH "The shared/ folder (fixtures, peers) beside the checkout")
