aniclipart_add_test(core_tests SOURCES atomic_file_test.cpp progress_test.cpp DEPS aniclipart::core)
