// Fuzz target: the CAN frame decoder and the sensor-set assembler
// (hal/can), fed a sequence of 12-byte frame records (can_record.hpp).
// Checks beyond "no crash": a frame that decodes re-encodes to exactly the
// same id, DLC and payload (the codec is a bijection on valid frames);
// every rejection maps to one rx counter; a completed sensor set has all
// four frames of one cycle, is not the previous set's cycle nor one of the
// stale_window cycles before it, and has only the seven valid bits. Frames
// arrive 10 ms apart, so the one-period rule is exercised too.
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "can_record.hpp"
#include "fuzz_util.hpp"
#include "rprime/can/messages.hpp"
#include "rprime/can/sensor_assembler.hpp"

namespace {

using namespace rprime;
using rprime::fuzz::check;

core::result<hal::can_frame> reencode(const can::message& m) {
  switch (m.k) {
    case can::kind::stop: return can::encode(m.stop);
    case can::kind::motor_cmd: return can::encode(m.motor);
    case can::kind::sonar: return can::encode(m.sonar);
    case can::kind::bump: return can::encode(m.bump);
    case can::kind::robot_status: return can::encode_robot_status(m.status);
    case can::kind::controller_status: return can::encode_controller_status(m.status);
  }
  return core::status::invalid_argument;
}

}  // namespace

// NOLINTNEXTLINE(readability-identifier-naming): the entry point libFuzzer calls
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  can::sensor_assembler assembler;
  can::rx_counters rx;
  std::uint32_t failures = 0;
  bool have_set = false;
  std::uint8_t last_cycle = 0;
  hal::millis now = 0;
  for (std::size_t off = 0; off + fuzz::can_record_size <= size; off += fuzz::can_record_size, now += 10) {
    const hal::can_frame f = fuzz::can_record(data + off);
    const core::result<can::message> m = can::decode(f);
    if (!m.ok()) {
      const can::rx_counters before = rx;
      rx.count_error(m.error(), f);
      ++failures;
      check(rx.rejected() + rx.error_frames == before.rejected() + before.error_frames + 1,
            "a decode failure was not counted exactly once");
      if (f.error) check(m.error() == core::status::bus_error, "an error frame decoded as something else");
      continue;
    }
    check(!f.error && !f.extended, "an error frame or an extended id decoded");
    const core::result<hal::can_frame> back = reencode(m.value());
    check(back.ok(), "a decoded message does not encode");
    const hal::can_frame& g = back.value();
    check(g.id == f.id && g.dlc == f.dlc && !g.extended && !g.error, "re-encoded frame has another id or DLC");
    check(std::memcmp(g.data, f.data, 8) == 0, "re-encoded frame has another payload");

    bool completed = false;
    if (m.value().k == can::kind::sonar) {
      check(m.value().sonar.part < can::sonar_frame_count, "sonar frame part out of range");
      completed = assembler.feed(m.value().sonar, now, rx);
    } else if (m.value().k == can::kind::bump) {
      completed = assembler.feed(m.value().bump, now, rx);
    }
    if (completed) {
      const can::sensor_set& s = assembler.latest();
      check(assembler.has_set(), "completed but has_set() is false");
      check((s.valid_mask & 0x80) == 0, "valid_mask has a bit past disc 6");
      check(s.bump.cycle == s.cycle, "sensor set's bump frame is from another cycle");
      if (have_set) {
        check(static_cast<std::uint8_t>(last_cycle - s.cycle) > can::assembler_config{}.stale_window,
              "a sensor set of the previous set's cycle or a stale one");
      }
      have_set = true;
      last_cycle = s.cycle;
    }
  }
  check(rx.rejected() + rx.error_frames == failures, "rx counters do not add up to the decode failures");
  return 0;
}
