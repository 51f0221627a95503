set(_rig_test_sources rig_test.cpp geometry_test.cpp keypoint_files_test.cpp medial_tree_test.cpp)
set(_rig_test_svg)
if(TARGET aniclipart::svg)
  list(APPEND _rig_test_sources official_formats_test.cpp corpus_test.cpp bitmap_test.cpp figures_test.cpp
       rig_quality_test.cpp)
  set(_rig_test_svg aniclipart::svg)
endif()
aniclipart_add_test(rig_tests
  SOURCES ${_rig_test_sources}
  DEPS aniclipart::rig aniclipart::rig_bitmap ${_rig_test_svg})
if(TARGET aniclipart::svg)
  # 200 openclipart people/animals + 200 twemoji files: minutes, so labelled slow.
  aniclipart_add_test(rig_corpus_tests
    SOURCES corpus_test.cpp
    DEPS aniclipart::rig aniclipart::svg
    LABELS slow)
  target_compile_definitions(rig_corpus_tests PRIVATE ANICLIPART_RIG_FULL_CORPUS)
endif()
if(TARGET aniclipart::svg AND TARGET aniclipart::imageio)
  # The CLI command itself, driven through CLI11 without the rest of the CLI (which needs every module).
  aniclipart_add_test(rig_cli_tests
    SOURCES cli_rig_test.cpp ${PROJECT_SOURCE_DIR}/apps/cli/command_rig.cpp
    DEPS aniclipart::rig aniclipart::svg aniclipart::imageio CLI11::CLI11 nlohmann_json::nlohmann_json)
  target_include_directories(rig_cli_tests PRIVATE ${PROJECT_SOURCE_DIR}/apps/cli)
endif()
if(TARGET aniclipart::svg AND TARGET aniclipart::deform)
  # The bitmap route against the vector route (rig → ARAP → warp_texture vs warp_scene → render).
  aniclipart_add_test(rig_bitmap_tests
    SOURCES bitmap_pipeline_test.cpp
    DEPS aniclipart::rig aniclipart::rig_bitmap aniclipart::svg aniclipart::deform)
  if(TARGET aniclipart::imageio)
    # rig / pose / normalize on PNG input, driven through CLI11 (per-test scratch folders).
    aniclipart_add_test(rig_bitmap_cli_tests
      SOURCES cli_bitmap_test.cpp ${PROJECT_SOURCE_DIR}/apps/cli/command_rig.cpp
              ${PROJECT_SOURCE_DIR}/apps/cli/command_pose.cpp ${PROJECT_SOURCE_DIR}/apps/cli/command_normalize.cpp
      DEPS aniclipart::rig aniclipart::rig_bitmap aniclipart::svg aniclipart::deform aniclipart::raster aniclipart::imageio CLI11::CLI11
           nlohmann_json::nlohmann_json)
    target_include_directories(rig_bitmap_cli_tests PRIVATE ${PROJECT_SOURCE_DIR}/apps/cli)
    # The pose command may play through the anim module (and write frames through video) when built.
    foreach(m anim video)
      if(TARGET aniclipart::${m})
        target_link_libraries(rig_bitmap_cli_tests PRIVATE aniclipart::${m})
      endif()
    endforeach()
  endif()
endif()
