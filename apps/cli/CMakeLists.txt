# The thin CLI: argument parsing and exit codes only; every command calls the library.
# Three binaries: `aniclipart-full` has every command (LibTorch, the video libraries, …);
# `aniclipart` is the front users call: it runs render, inspect, normalize and --version itself
# (linked without LibTorch, so it starts in milliseconds), execs `aniclipart-rig` (CGAL, OpenCV, no
# LibTorch) for rig, `aniclipart-export` (no LibTorch) for export and aniclipart-full for the rest.
set(cli_sources main.cpp)
foreach(f command_render.cpp command_inspect.cpp command_normalize.cpp command_dev.cpp command_rig.cpp command_pose.cpp
    command_export.cpp command_eval.cpp command_animate.cpp command_studio.cpp command_batch.cpp)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${f})
    list(APPEND cli_sources ${f})
  endif()
endforeach()
add_executable(aniclipart-full ${cli_sources})
# Commands still being built up register only when their file exists (main.cpp checks these).
foreach(c export eval animate studio batch)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/command_${c}.cpp)
    string(TOUPPER ${c} C)
    target_compile_definitions(aniclipart-full PRIVATE ANICLIPART_CLI_HAS_${C}=1)
  endif()
endforeach()
target_link_libraries(aniclipart-full PRIVATE aniclipart::core aniclipart_torch CLI11::CLI11 nlohmann_json::nlohmann_json)
if(TARGET aniclipart_imageio)
  target_link_libraries(aniclipart-full PRIVATE aniclipart::imageio)
endif()
foreach(m svg raster models rig rig_bitmap motion deform guidance video vector_anim anim eval animate studio batch)
  if(TARGET aniclipart_${m})
    target_link_libraries(aniclipart-full PRIVATE aniclipart::${m})
  endif()
endforeach()

add_executable(aniclipart launcher.cpp command_render.cpp command_inspect.cpp command_normalize.cpp)
target_link_libraries(aniclipart PRIVATE aniclipart::core aniclipart::svg aniclipart::raster_core aniclipart::imageio
                      CLI11::CLI11 nlohmann_json::nlohmann_json)
# rig: CGAL and OpenCV but no LibTorch, in its own binary so that the front stays small.
add_executable(aniclipart-rig launcher.cpp command_rig.cpp)
target_compile_definitions(aniclipart-rig PRIVATE ANICLIPART_LAUNCHER_RIG=1)
target_link_libraries(aniclipart-rig PRIVATE aniclipart::core aniclipart::svg aniclipart::rig aniclipart::imageio
                      CLI11::CLI11 nlohmann_json::nlohmann_json)
# export: baking on plain arrays (Eigen) and the encoders, no LibTorch.
add_executable(aniclipart-export launcher.cpp command_export.cpp)
target_compile_definitions(aniclipart-export PRIVATE ANICLIPART_LAUNCHER_EXPORT=1)
target_link_libraries(aniclipart-export PRIVATE aniclipart::core aniclipart::anim_core aniclipart::svg
                      CLI11::CLI11 nlohmann_json::nlohmann_json)
add_dependencies(aniclipart aniclipart-full aniclipart-rig aniclipart-export)  # building the front builds what it hands over to
install(TARGETS aniclipart aniclipart-rig aniclipart-export aniclipart-full RUNTIME DESTINATION bin)
