aniclipart_add_test(cli_tests SOURCES render_cli_test.cpp DEPS aniclipart::imageio)
target_compile_definitions(cli_tests PRIVATE ANICLIPART_CLI="$<TARGET_FILE:aniclipart>")
add_dependencies(cli_tests aniclipart)
