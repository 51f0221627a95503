# The studio: its JSON API against a real server on loopback (C++), and the page in headless Chromium
# (label "browser": `ctest -LE browser` skips it).
find_package(PkgConfig REQUIRED)
pkg_check_modules(CPP_HTTPLIB_TESTS REQUIRED IMPORTED_TARGET cpp-httplib)
aniclipart_add_test(studio_tests
  SOURCES studio_api_test.cpp
  DEPS aniclipart::studio PkgConfig::CPP_HTTPLIB_TESTS nlohmann_json::nlohmann_json)
