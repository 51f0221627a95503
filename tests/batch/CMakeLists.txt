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
# On a real Slurm: the test starts its own single-node cluster on loopback (tests/batch/slurm_cluster.sh).
if(TARGET aniclipart)
  add_test(NAME batch_slurm.array_requeue_resume
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_batch_test.sh $<TARGET_FILE:aniclipart> ${ANICLIPART_SHARED_DIR}
            ${PROJECT_SOURCE_DIR})
  set_tests_properties(batch_slurm.array_requeue_resume PROPERTIES LABELS "slurm" SKIP_RETURN_CODE 77 TIMEOUT 900)
endif()
