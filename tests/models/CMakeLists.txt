aniclipart_add_test(models_tests
  SOURCES
    safetensors_test.cpp
    weights_test.cpp
    clip_tokenizer_test.cpp
    clip_text_model_test.cpp
    clip_model_test.cpp
    unet3d_test.cpp
    unet2d_test.cpp
    vae_test.cpp
    ddim_test.cpp
    text_to_video_test.cpp
  DEPS aniclipart::models)
# The tests read JSON fixtures: nlohmann-json is header-only (package, or the include dir src/models found).
if(NOT TARGET nlohmann_json::nlohmann_json)
  find_package(nlohmann_json 3 QUIET)
endif()
if(TARGET nlohmann_json::nlohmann_json)
  target_link_libraries(models_tests PRIVATE nlohmann_json::nlohmann_json)
elseif(ANICLIPART_NLOHMANN_INCLUDE)
  target_include_directories(models_tests PRIVATE ${ANICLIPART_NLOHMANN_INCLUDE})
endif()
# The dev CLI end to end (needs the aniclipart executable).
if(TARGET aniclipart)
  aniclipart_add_test(models_cli_tests
    SOURCES
      dev_cli_test.cpp
      dev_t2v_cli_test.cpp
    DEPS aniclipart::models)
  add_dependencies(models_cli_tests aniclipart)
  target_compile_definitions(models_cli_tests PRIVATE ANICLIPART_CLI="$<TARGET_FILE:aniclipart>")
endif()

# Full-size networks with random weights (minutes, GBs of memory): ctest -L slow.
aniclipart_add_test(models_slow_tests
  SOURCES
    full_size_text_encoder_test.cpp
  DEPS aniclipart::models
  LABELS slow)
