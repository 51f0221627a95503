find_package(ZLIB REQUIRED)
set(deform_test_sources arap_test.cpp arap_reference_test.cpp lbs_test.cpp warp_test.cpp)
set(deform_test_deps aniclipart::deform ZLIB::ZLIB)
if(TARGET aniclipart::motion)
  list(APPEND deform_test_sources pipeline_test.cpp)  # trajectories → ARAP → warp
  list(APPEND deform_test_deps aniclipart::motion)
endif()
if(TARGET aniclipart::deform_cpu)
  list(APPEND deform_test_sources deform_cpu_test.cpp)  # the Eigen playback solvers against the tensor ones
  list(APPEND deform_test_deps aniclipart::deform_cpu)
endif()
aniclipart_add_test(deform_tests SOURCES ${deform_test_sources} DEPS ${deform_test_deps})
target_include_directories(deform_tests PRIVATE ${PROJECT_SOURCE_DIR}/src/deform)
if(TARGET aniclipart::anim AND TARGET aniclipart::video)
  # The pose command (and the rig command that makes its input), driven through CLI11.
  aniclipart_add_test(deform_cli_tests
    SOURCES cli_pose_test.cpp ${PROJECT_SOURCE_DIR}/apps/cli/command_pose.cpp ${PROJECT_SOURCE_DIR}/apps/cli/command_rig.cpp
    DEPS aniclipart::anim aniclipart::video aniclipart::deform aniclipart::rig aniclipart::svg aniclipart::raster
         aniclipart::imageio CLI11::CLI11
         nlohmann_json::nlohmann_json)
  target_include_directories(deform_cli_tests PRIVATE ${PROJECT_SOURCE_DIR}/apps/cli)
endif()
