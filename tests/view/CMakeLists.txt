# The live view (label `view`): the publisher, request screening, the JSON
# schema, and the HTTP server over real sockets (cpp-httplib's client).
find_package(PkgConfig REQUIRED)
pkg_check_modules(CPPHTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
rprime_add_test(view_test LABELS view
  SOURCES publisher_test.cpp request_check_test.cpp json_test.cpp server_test.cpp
  LIBS rprime::sim_view PkgConfig::CPPHTTPLIB)
