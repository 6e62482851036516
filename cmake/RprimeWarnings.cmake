# rprime_warnings(<target>): the project's warning set. With RPRIME_WERROR
# (the `dev` preset) every warning is an error.
add_library(rprime_warnings INTERFACE)
target_compile_options(rprime_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast
  -Wcast-align -Woverloaded-virtual -Wimplicit-fallthrough -Wundef)
if(RPRIME_WERROR)
  target_compile_options(rprime_warnings INTERFACE -Werror)
endif()

# Extra strictness for freestanding code (core/, portable hal/ parts).
add_library(rprime_freestanding_flags INTERFACE)
target_compile_options(rprime_freestanding_flags INTERFACE
  -Wconversion -Wsign-conversion -Wdouble-promotion
  $<$<COMPILE_LANGUAGE:CXX>:-fno-exceptions -fno-rtti -fno-threadsafe-statics>)
