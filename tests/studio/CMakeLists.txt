# The studio: its JSON API against a real server on loopback (C++), and the page in headless Chromium
# (label "browser": `ctest -LE browser` skips it).
find_package(PkgConfig REQUIRED)
pkg_check_modules(CPP_HTTPLIB_TESTS REQUIRED IMPORTED_TARGET cpp-httplib)
aniclipart_add_test(studio_tests
  SOURCES studio_api_test.cpp
  DEPS aniclipart::studio PkgConfig::CPP_HTTPLIB_TESTS nlohmann_json::nlohmann_json)

# The page in a real browser: Debian's chromium driven by puppeteer-core (scripts/setup.sh installs it into
# third_party/node). Exit code 77 = skipped (node, puppeteer-core or chromium missing).
find_program(ANICLIPART_NODE node)
if(ANICLIPART_NODE AND TARGET aniclipart)
  add_test(NAME studio_browser.open_rig_pose_run_download
    COMMAND ${ANICLIPART_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/browser/studio_browser_test.mjs
            --cli $<TARGET_FILE:aniclipart> --model ${ANICLIPART_SHARED_DIR}/fixtures/tiny-t2v
            --workspace ${CMAKE_CURRENT_BINARY_DIR}/browser_workspace)
  set_tests_properties(studio_browser.open_rig_pose_run_download PROPERTIES
    LABELS "browser" SKIP_RETURN_CODE 77 TIMEOUT 600)
endif()
