aniclipart_add_test(animate_tests
  SOURCES point_mlp_test.cpp lr_schedule_test.cpp skeleton_loss_test.cpp animate_options_test.cpp optimize_test.cpp
          run_test.cpp
  DEPS aniclipart::animate aniclipart::rig aniclipart::svg)
# The command itself (needs the CLI, i.e. a build with every module).
if(TARGET aniclipart)
  aniclipart_add_test(animate_cli_tests SOURCES animate_cli_test.cpp DEPS aniclipart::animate)
  target_compile_definitions(animate_cli_tests PRIVATE ANICLIPART_CLI="$<TARGET_FILE:aniclipart>")
  add_dependencies(animate_cli_tests aniclipart)
endif()
