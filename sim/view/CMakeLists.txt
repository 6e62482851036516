# rprime::sim_view: the live web view of the simulator and the replay of a
# run's folder. The stepping thread fills a fixed-size snapshot and offers
# it to a single-slot publisher (never waits); an HTTP server (Debian's
# cpp-httplib) on its own threads serves the page (web/, no build step,
# nothing from the internet) and a Server-Sent Events stream of JSON
# snapshots (nlohmann-json). Host-only.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CPPHTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)

rprime_add_library(rprime_sim_view ALIAS sim_view
  SOURCES
    src/publisher.cpp
    src/snapshot_json.cpp
    src/web_files.cpp
    src/request_check.cpp
    src/server.cpp
    src/address.cpp
  PUBLIC rprime::sim rprime::posix nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE PkgConfig::CPPHTTPLIB)
# find_web_root() looks in $RPRIME_VIEW_DIR, then in posix::data_dir()'s
# view/ (an install's share/rprime/view; a build tree's links to web/).

include(GNUInstallDirs)
install(FILES web/index.html web/view.js web/view.css DESTINATION ${CMAKE_INSTALL_DATADIR}/rprime/view)
