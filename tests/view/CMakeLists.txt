# The live view (label `view`): the publisher, request screening, the JSON
# schema, and the HTTP server over real sockets (cpp-httplib's client).
find_package(PkgConfig REQUIRED)
pkg_check_modules(CPPHTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
rprime_add_test(view_test LABELS view
  SOURCES publisher_test.cpp request_check_test.cpp json_test.cpp server_test.cpp tsan_suppressions.cpp
  LIBS rprime::sim_view PkgConfig::CPPHTTPLIB)

# The page in headless Chromium (label `browser`, CI stage 45-browser):
# skipped (77) without chromium/chromedriver/selenium unless
# RPRIME_BROWSER_REQUIRED=1. One browser at a time.
foreach(case live-sim live-train reconnect replay)
  add_test(NAME view_browser_${case}
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/browser_test.py ${case}
            --rprime $<TARGET_FILE:rprime> --sim $<TARGET_FILE:rprime-sim> --out ${CMAKE_CURRENT_BINARY_DIR}/screens)
  set_tests_properties(view_browser_${case} PROPERTIES
    LABELS browser SKIP_RETURN_CODE 77 RESOURCE_LOCK chromium TIMEOUT 120)
endforeach()
