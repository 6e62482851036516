# Install and export rules for rprime as a library (included once, at the
# end of the top-level CMakeLists.txt, after every target exists).
#
# `cmake --install <build> [--prefix P]` installs:
#   include/rprime/...                 the public headers, and the generated
#                                      rprime/version.hpp
#   lib/librprime_*.a                  the static libraries that exist in
#                                      this build (bare-metal builds have
#                                      fewer: no posix, socketcan, sim)
#   lib/rprime/objects/...             rprime::panic_host (an object library)
#   lib/cmake/rprime/                  the CMake package: find_package(rprime)
#                                      gives rprime::core, rprime::control, ...
#   lib/pkgconfig/rprime.pc            core + hal + control for pkg-config
#   bin/rprime, rprime-sim, rprime-linux, rprime-can-dbc   (where built)
#   share/doc/rprime/                  LICENSE, README, CHANGELOG, PORTING.md,
#                                      examples/my_robot
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(RPRIME_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/rprime CACHE STRING
  "Where the rprime CMake package files are installed (relative to the prefix)")

# rprime/version.hpp, generated into the build tree and seen through rprime::core.
set(_rprime_gen_inc ${PROJECT_BINARY_DIR}/generated/include)
configure_file(${CMAKE_CURRENT_LIST_DIR}/rprime_version.hpp.in ${_rprime_gen_inc}/rprime/version.hpp @ONLY)
target_include_directories(rprime_core PUBLIC $<BUILD_INTERFACE:${_rprime_gen_inc}>)
install(FILES ${_rprime_gen_inc}/rprime/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/rprime)

# <target> -> exported name (rprime::<name>) and the folder with its headers.
set(_rprime_exports
  "rprime_core|core|core/include"
  "rprime_hal|hal|hal/include"
  "rprime_control|control|control/include"
  "rprime_panic_host|panic_host|"
  "rprime_psos|psos|hal/psos/include"
  "rprime_can|can|hal/can/include"
  "rprime_posix|posix|hal/posix/include"
  "rprime_socketcan|socketcan|"
  "rprime_can_dbc|can_dbc|"
  "rprime_store|store|targets/cortex-m/store/include"
  "rprime_sim_world|sim|sim/world/include"
  "rprime_sim_psos|sim_psos|sim/psos/include"
  "rprime_sim_can|sim_can|sim/can/include")

set(_rprime_exported "")
set(_rprime_installed "")
foreach(entry IN LISTS _rprime_exports)
  string(REPLACE "|" ";" parts "${entry}")
  list(GET parts 0 tgt)
  list(GET parts 1 name)
  list(GET parts 2 incdir)
  if(NOT TARGET ${tgt})
    continue()
  endif()
  set_target_properties(${tgt} PROPERTIES EXPORT_NAME ${name})
  get_target_property(type ${tgt} TYPE)
  if(type STREQUAL "OBJECT_LIBRARY")
    install(TARGETS ${tgt} EXPORT rprimeTargets
      OBJECTS DESTINATION ${CMAKE_INSTALL_LIBDIR}/rprime/objects)
  else()
    install(TARGETS ${tgt} EXPORT rprimeTargets
      ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
      LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  endif()
  if(incdir)
    install(DIRECTORY ${PROJECT_SOURCE_DIR}/${incdir}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
      FILES_MATCHING PATTERN "*.hpp" PATTERN "*.h")
  endif()
  list(APPEND _rprime_exported ${name})
  list(APPEND _rprime_installed ${tgt})
endforeach()

# The build's warning sets reach the export only as $<LINK_ONLY:...> of the
# static libraries (they carry compile options, no link options), so
# consumers get nothing from them; they must still be in the export set.
foreach(tgt rprime_warnings rprime_freestanding_flags)
  string(REPLACE "rprime_" "detail_" name ${tgt})
  set_target_properties(${tgt} PROPERTIES EXPORT_NAME ${name})
  install(TARGETS ${tgt} EXPORT rprimeTargets)
endforeach()

# Programs without an install rule of their own.
foreach(prog rprime-linux rprime-can-dbc)
  if(TARGET ${prog})
    install(TARGETS ${prog} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endif()
endforeach()

# `cmake --build <dir> --target rprime_installables` builds exactly what
# `cmake --install` needs (not the tests or benchmarks).
add_custom_target(rprime_installables)
foreach(tgt IN LISTS _rprime_installed ITEMS rprime rprime-sim rprime-linux rprime-can-dbc)
  if(TARGET ${tgt})
    add_dependencies(rprime_installables ${tgt})
  endif()
endforeach()

# Licence, changes, the porting guide and the example consumer.
install(FILES ${PROJECT_SOURCE_DIR}/LICENSE ${PROJECT_SOURCE_DIR}/README.md ${PROJECT_SOURCE_DIR}/CHANGELOG.md
  ${PROJECT_SOURCE_DIR}/docs/PORTING.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/examples/my_robot DESTINATION ${CMAKE_INSTALL_DOCDIR}/examples
  PATTERN build-make EXCLUDE PATTERN .gitignore EXCLUDE)

install(EXPORT rprimeTargets NAMESPACE rprime:: DESTINATION ${RPRIME_INSTALL_CMAKEDIR})

if(TARGET rprime_sim_world)
  set(RPRIME_NEEDS_TOMLPLUSPLUS ON)
else()
  set(RPRIME_NEEDS_TOMLPLUSPLUS OFF)
endif()
set(RPRIME_COMPONENTS ${_rprime_exported})
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/rprimeConfig.cmake.in
  ${PROJECT_BINARY_DIR}/rprimeConfig.cmake
  INSTALL_DESTINATION ${RPRIME_INSTALL_CMAKEDIR})
# 0.x: a minor bump may break the API (semver), so only the same minor matches.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/rprimeConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/rprimeConfig.cmake ${PROJECT_BINARY_DIR}/rprimeConfigVersion.cmake
  DESTINATION ${RPRIME_INSTALL_CMAKEDIR})

# pkg-config: the prefix is found relative to the .pc file (${pcfiledir}),
# so `cmake --install --prefix` anywhere and relocating the tree both work.
set(_rprime_pc_dir ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
if(IS_ABSOLUTE "${CMAKE_INSTALL_LIBDIR}")
  set(_rprime_pc_prefix_line "prefix=${CMAKE_INSTALL_PREFIX}")
else()
  file(RELATIVE_PATH _rprime_up /_/${_rprime_pc_dir} /_)
  string(REGEX REPLACE "/$" "" _rprime_up "${_rprime_up}")
  set(_rprime_pc_prefix_line "prefix=\${pcfiledir}/${_rprime_up}")
endif()
configure_file(${CMAKE_CURRENT_LIST_DIR}/rprime.pc.in ${PROJECT_BINARY_DIR}/rprime.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/rprime.pc DESTINATION ${_rprime_pc_dir})
