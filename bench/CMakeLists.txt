# Benchmarks of every hot path (Google Benchmark). Figures go to docs/BENCHMARKS.md.
foreach(b svg raster models rig deform guidance export animate studio)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${b}_bench.cpp AND TARGET aniclipart_${b})
    add_executable(bench_${b} ${b}_bench.cpp)
    target_link_libraries(bench_${b} PRIVATE aniclipart_${b} benchmark::benchmark)
    # Benchmarks read real clipart: give them the parser and PNG I/O where those are built.
    foreach(extra svg imageio)
      if(TARGET aniclipart_${extra})
        target_link_libraries(bench_${b} PRIVATE aniclipart_${extra})
      endif()
    endforeach()
    target_include_directories(bench_${b} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
    if(b STREQUAL "deform" AND TARGET aniclipart_deform_cpu)
      target_link_libraries(bench_deform PRIVATE aniclipart_deform_cpu)  # the playback solver beside the tensor one
    endif()
    target_compile_definitions(bench_${b} PRIVATE ANICLIPART_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                  ANICLIPART_SHARED_DIR="${ANICLIPART_SHARED_DIR}")
  endif()
endforeach()

# The studio's private headers (ProjectStore) and the HTTP client.
if(TARGET bench_studio)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(CPP_HTTPLIB_BENCH REQUIRED IMPORTED_TARGET cpp-httplib)
  target_include_directories(bench_studio PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(bench_studio PRIVATE PkgConfig::CPP_HTTPLIB_BENCH nlohmann_json::nlohmann_json)
endif()

# Raster export formats (module video): GIF, WebP, MP4, PNG sequence, sprite sheet of a rendered
# clipart animation (the test animations of tests/video, which need the svg and raster modules).
if(TARGET aniclipart_video AND TARGET aniclipart_raster AND TARGET aniclipart_svg)
  add_executable(bench_video video_bench.cpp)
  target_link_libraries(bench_video PRIVATE aniclipart_video aniclipart_raster aniclipart_svg aniclipart_imageio
                                            benchmark::benchmark)
  target_include_directories(bench_video PRIVATE ${PROJECT_SOURCE_DIR}/tests ${PROJECT_SOURCE_DIR}/tests/video)
  target_compile_definitions(bench_video PRIVATE ANICLIPART_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                 ANICLIPART_SHARED_DIR="${ANICLIPART_SHARED_DIR}"
                                                 ANICLIPART_VIDEO_TEST_CLIPART=1)
endif()

# Vector animation export (module vector_anim): animated SVG, Lottie, dotLottie, HTML preview.
if(TARGET aniclipart_vector_anim)
  add_executable(bench_vector_anim vector_anim_bench.cpp)
  target_link_libraries(bench_vector_anim PRIVATE aniclipart_vector_anim aniclipart_svg benchmark::benchmark)
endif()

# Rig quality report (not a Google Benchmark): official examples and corpora, docs/rigging.md.
if(TARGET aniclipart_rig AND TARGET aniclipart_svg)
  add_executable(bench_rig_quality rig_quality.cpp)
  target_link_libraries(bench_rig_quality PRIVATE aniclipart_rig aniclipart_svg aniclipart_imageio)
  target_include_directories(bench_rig_quality PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(bench_rig_quality PRIVATE ANICLIPART_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                        ANICLIPART_SHARED_DIR="${ANICLIPART_SHARED_DIR}")
endif()

# The GPU benchmark program (bench/cuda/t2v_cuda_bench.cpp) also builds in the main tree, so CI keeps it
# compiling and it can be smoke-run on the CPU: t2v_cuda_bench --device cpu --tiny --dtypes fp32 with the
# tiny-t2v / tiny-sd configs (bench/cuda/bench_t2v.sh builds it against a CUDA LibTorch for the real figures).
if(TARGET aniclipart_guidance)
  add_executable(t2v_cuda_bench cuda/t2v_cuda_bench.cpp)
  target_link_libraries(t2v_cuda_bench PRIVATE aniclipart_guidance aniclipart_models)
  target_compile_definitions(t2v_cuda_bench PRIVATE T2V_BENCH_SDS=1)
endif()
