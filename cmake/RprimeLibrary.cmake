# rprime_add_library(<target> ALIAS <name> [FREESTANDING] SOURCES <src>...
#                    [PUBLIC <lib>...] [PRIVATE <lib>...])
#
# One of rprime's libraries: a static library <target>, also known as
# rprime::<name> (the name RprimeInstall exports it under), built as C++20
# with the project's warnings (rprime_warnings). Its public headers are the
# include/ folder beside the calling CMakeLists.txt, seen from the build tree
# and, once installed, from the prefix's include/. FREESTANDING adds
# rprime_freestanding_flags (cmake/RprimeWarnings.cmake: no exceptions; no
# RTTI on bare metal only). PUBLIC and PRIVATE are its link dependencies.
function(rprime_add_library target)
  cmake_parse_arguments(L "FREESTANDING" "ALIAS" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  if(NOT L_ALIAS OR NOT L_SOURCES)
    message(FATAL_ERROR "rprime_add_library(${target}): ALIAS and SOURCES are required")
  endif()
  add_library(${target} STATIC ${L_SOURCES})
  add_library(rprime::${L_ALIAS} ALIAS ${target})
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:include>)
  target_compile_features(${target} PUBLIC cxx_std_20)
  target_link_libraries(${target} PUBLIC ${L_PUBLIC} PRIVATE ${L_PRIVATE} rprime_warnings)
  if(L_FREESTANDING)
    target_link_libraries(${target} PRIVATE rprime_freestanding_flags)
  endif()
endfunction()
