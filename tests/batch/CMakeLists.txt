# The batch module (unit tests), `aniclipart batch` end to end with the tiny model, and on a real
# single-node Slurm started by the test (label "slurm"; skipped when slurm-wlm is not installed).
aniclipart_add_test(batch_tests
  SOURCES batch_test.cpp
  DEPS aniclipart::batch)
if(TARGET aniclipart)
  aniclipart_add_test(batch_cli_tests
    SOURCES batch_cli_test.cpp
    DEPS aniclipart::core nlohmann_json::nlohmann_json)
  add_dependencies(batch_cli_tests aniclipart)
  target_compile_definitions(batch_cli_tests PRIVATE ANICLIPART_CLI="$<TARGET_FILE:aniclipart>")
endif()
