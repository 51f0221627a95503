# aniclipart_add_module(NAME SOURCES a.cpp ... [PUBLIC_DEPS ...] [PRIVATE_DEPS ...] [PCH_TORCH])
# Creates the static library aniclipart_<NAME> with the alias aniclipart::<NAME>.
# Public headers live in include/aniclipart/<NAME>/, sources in src/<NAME>/.
function(aniclipart_add_module name)
  cmake_parse_arguments(M "PCH_TORCH" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(aniclipart_${name} STATIC ${M_SOURCES})
  add_library(aniclipart::${name} ALIAS aniclipart_${name})
  target_include_directories(aniclipart_${name}
    PUBLIC ${PROJECT_SOURCE_DIR}/include
    PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(aniclipart_${name} PUBLIC ${M_PUBLIC_DEPS} PRIVATE ${M_PRIVATE_DEPS})
  target_compile_options(aniclipart_${name} PRIVATE -Wall -Wextra -Wno-unused-parameter)
  if(M_PCH_TORCH AND ANICLIPART_USE_PCH)
    target_precompile_headers(aniclipart_${name} REUSE_FROM aniclipart_torch_pch)
  endif()
endfunction()

# aniclipart_add_test(NAME SOURCES ... DEPS ... [LABELS ...])
# One GoogleTest executable per module; tests are discovered into CTest with the given labels.
function(aniclipart_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;DEPS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_DEPS} aniclipart_test_support GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    ANICLIPART_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    ANICLIPART_SHARED_DIR="${ANICLIPART_SHARED_DIR}")
  set(labels ${T_LABELS})
  if(NOT labels)
    set(labels fast)
  endif()
  # Test names in CTest are prefixed with the executable ("raster_tests.render_scene.…"), so
  # `ctest -R raster_` selects a module.
  # One OpenBLAS thread under LibTorch's own threads, as the CLI front sets it (README): no
  # oversubscribed cores, and the same BLAS numerics in the test processes as in the CLI they run.
  gtest_discover_tests(${name} TEST_PREFIX "${name}." PROPERTIES LABELS "${labels}" ENVIRONMENT "OPENBLAS_NUM_THREADS=1"
                       DISCOVERY_TIMEOUT 60)
endfunction()
