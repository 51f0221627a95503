aniclipart_add_test(cli_tests SOURCES render_cli_test.cpp export_cli_test.cpp eval_cli_test.cpp DEPS aniclipart::imageio nlohmann_json::nlohmann_json)
target_compile_definitions(cli_tests PRIVATE ANICLIPART_CLI="$<TARGET_FILE:aniclipart>")
add_dependencies(cli_tests aniclipart)
