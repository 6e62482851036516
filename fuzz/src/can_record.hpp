// The 12-byte CAN frame record of the CAN fuzz targets:
//   [flags][id lo][id hi][dlc][data 0..7]
// flags bit 0: extended id (the 16 id bits as a 29-bit id); bit 1: an
// error frame (the id bits are the error class); bit 2: the id is the
// (id lo % 8)-th id of the message set instead (so mutations stay on the
// bus's ids). dlc is taken modulo 16; data past min(dlc, 8) is zeroed, as
// can_frame requires.
#pragma once

#include <cstddef>
#include <cstdint>

#include "rprime/can/message_set.hpp"
#include "rprime/hal/can_port.hpp"

namespace rprime::fuzz {

inline constexpr std::size_t can_record_size = 12;

// Builds the frame of record r[0, can_record_size).
inline hal::can_frame can_record(const std::uint8_t* r) {
  constexpr std::uint16_t ids[8] = {can::id::stop,    can::id::motor_cmd, can::id::sonar_a,      can::id::sonar_b,
                                    can::id::sonar_c, can::id::bump,      can::id::robot_status, can::id::controller_status};
  hal::can_frame f;
  const std::uint8_t flags = r[0];
  const auto raw_id = static_cast<std::uint16_t>(r[1] | (r[2] << 8));
  f.extended = (flags & 1) != 0;
  f.error = (flags & 2) != 0;
  if ((flags & 4) != 0) {
    f.id = ids[r[1] % 8];
  } else {
    f.id = f.extended || f.error ? raw_id : (raw_id & 0x7FFu);
  }
  f.dlc = static_cast<std::uint8_t>(r[3] & 0x0F);
  const std::size_t n = f.dlc < 8 ? f.dlc : 8;
  for (std::size_t i = 0; i < n; ++i) f.data[i] = r[4 + i];
  return f;
}

}  // namespace rprime::fuzz
