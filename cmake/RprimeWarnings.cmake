# rprime_warnings(<target>): the project's warning set. With RPRIME_WERROR
# (the `dev` preset) every warning is an error.
add_library(rprime_warnings INTERFACE)
target_compile_options(rprime_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast
  -Wcast-align -Woverloaded-virtual -Wimplicit-fallthrough -Wundef)
if(RPRIME_WERROR)
  target_compile_options(rprime_warnings INTERFACE -Werror)
endif()

# Extra strictness for freestanding code (core/, the portable hal/ backends,
# the flash store). Bare-metal builds get the full set: no exceptions, no
# RTTI. Host builds keep RTTI: the HAL implementations are polymorphic and
# UBSan's vptr check (asan preset) needs their typeinfo in the tests. The
# bare-metal builds (cross presets, and the psos/can Cortex-M0 checks)
# prove the code compiles without it.
add_library(rprime_freestanding_flags INTERFACE)
target_compile_options(rprime_freestanding_flags INTERFACE
  -Wconversion -Wsign-conversion -Wdouble-promotion
  $<$<COMPILE_LANGUAGE:CXX>:-fno-exceptions -fno-threadsafe-statics>
  $<$<AND:$<COMPILE_LANGUAGE:CXX>,$<BOOL:${RPRIME_BARE_METAL}>>:-fno-rtti>)
