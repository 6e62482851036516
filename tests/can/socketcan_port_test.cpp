// The SocketCAN port's argument checks and error messages, on any Linux
// kernel (with or without CAN): nothing here needs a CAN interface.
#include <catch2/catch.hpp>

#include <string>

#include "rprime/can/socketcan_port.hpp"

using namespace rprime;
using namespace rprime::can;

TEST_CASE("opening a missing interface says why, by name") {
  socketcan_port p;
  const core::status s = p.open("rpnone0", nullptr, 0);
  const std::string msg = p.error_message();
  INFO(msg);
  if (s == core::status::unsupported) {
    CHECK(msg.rfind("rpnone0: this kernel has no CAN support (", 0) == 0);
  } else {
    CHECK(s == core::status::not_found);
    CHECK(msg == "rpnone0: no such CAN interface");
  }
  CHECK_FALSE(p.is_open());
  CHECK(p.native_handle() == -1);
}

TEST_CASE("bad open arguments are refused before touching the kernel") {
  socketcan_port p;
  CHECK(p.open("", nullptr, 0) == core::status::invalid_argument);
  CHECK(std::string(p.error_message()).find("empty interface name") != std::string::npos);
  CHECK(p.open(nullptr, nullptr, 0) == core::status::invalid_argument);
  CHECK(p.open("a_name_that_is_too_long", nullptr, 0) == core::status::invalid_argument);
  CHECK(std::string(p.error_message()).find("longer than 15") != std::string::npos);
  const std::uint32_t wide[] = {0x800};
  CHECK(p.open("vcan0", wide, 1) == core::status::invalid_argument);
  CHECK(std::string(p.error_message()) == "vcan0: filter id is not an 11-bit id");
  std::uint32_t many[socketcan_port::max_filters + 1]{};
  CHECK(p.open("vcan0", many, socketcan_port::max_filters + 1) == core::status::invalid_argument);
  CHECK(p.open("vcan0", nullptr, 2) == core::status::invalid_argument);
}

TEST_CASE("a closed port refuses to send and poll") {
  socketcan_port p;
  hal::can_frame f;
  CHECK(p.send(f) == core::status::io_error);
  core::fixed_ring<hal::can_frame, 4> rx;
  CHECK(p.poll(rx, 0).error() == core::status::io_error);
  CHECK(std::string(p.error_message()).find("not open") != std::string::npos);
  f.dlc = 9;
  CHECK(p.send(f) == core::status::invalid_argument);  // checked by hal::can_port before the backend
}
