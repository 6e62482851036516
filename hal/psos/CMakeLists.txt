# rprime::psos: the Pioneer PSOS client (codec, SIP decoder, connection
# state machine, HAL backend). Portable and freestanding: it also builds for
# the Cortex-M firmware (the Cortex-M0 check test compiles every source with
# -fno-exceptions -fno-rtti). OS transports are in hal/posix.
rprime_add_library(rprime_psos ALIAS psos FREESTANDING
  SOURCES src/packet.cpp src/parser.cpp src/sip.cpp src/client.cpp src/backend.cpp
  PUBLIC rprime::hal)
