// Fuzz target: the controller's CAN link (hal/can robot: decoder,
// assembler, link supervision, HAL faces) on a fake port, fed the script
// of fuzz_util.hpp; a bytes record holds 12-byte frame records
// (can_record.hpp) that arrive before the next poll. Actions (0xF0 + n):
//   0 motor().set_velocity(v, w)   (two 16-bit arguments)
//   1 motor().stop()
//   2 send_action(argument % 4)
//   3 read every sonar disc and the bumper
//   4 the port's poll fails with bus_error / works again (toggles)
//   5 the port's send fails with bus_error / works again (toggles)
//   6 wait_sensors(argument ms)
//   7+ receive() only
// Checks beyond "no crash": every frame the link sends decodes; motor
// commands stay within 400 mm/s and 100 deg/s and go out only while the
// link is up; a link loss sends a stop (link_lost) and a zero motor_cmd;
// reads fail with link_down exactly while the link is down; the link is
// never up with a sensor set older than the timeout.
#include <cstddef>
#include <cstdint>

#include "can_record.hpp"
#include "fakes/fake_hal.hpp"
#include "fuzz_util.hpp"
#include "rprime/can/messages.hpp"
#include "rprime/can/robot.hpp"

namespace {

using namespace rprime;
using rprime::fuzz::check;

struct sent_watch {
  std::size_t seen = 0;
  bool motion = false;      // a motor_cmd with v or omega nonzero, or an action
  bool stop_lost = false;   // a stop frame with reason link_lost
  bool zero_motor = false;  // a zero velocity motor_cmd

  void scan(const std::vector<hal::can_frame>& sent) {
    motion = stop_lost = zero_motor = false;
    for (; seen < sent.size(); ++seen) {
      const core::result<can::message> m = can::decode(sent[seen]);
      check(m.ok(), "the link sent a frame that does not decode");
      const can::message& v = m.value();
      if (v.k == can::kind::motor_cmd) {
        check(v.motor.v_mm_s >= -400 && v.motor.v_mm_s <= 400 && v.motor.omega_cdeg_s >= -10000 &&
                  v.motor.omega_cdeg_s <= 10000,
              "the link sent an unclamped motor_cmd");
        const bool zero = v.motor.mode == can::motor_mode::velocity && v.motor.v_mm_s == 0 && v.motor.omega_cdeg_s == 0;
        if (zero) zero_motor = true;
        else motion = true;
      } else if (v.k == can::kind::stop && v.stop.reason == can::stop_reason::link_lost) {
        stop_lost = true;
      } else {
        check(v.k == can::kind::stop || v.k == can::kind::controller_status, "the link sent a robot's frame");
      }
    }
  }
};

}  // namespace

// NOLINTNEXTLINE(readability-identifier-naming): the entry point libFuzzer calls
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fakes::manual_clock clock(100);
  fakes::fake_can_port port;
  can::robot link(port, clock);
  sent_watch sent;
  fuzz::script s(data, size);
  for (;;) {
    const fuzz::script::record r = s.next();
    if (r.k == fuzz::script::kind::end) break;
    const bool was_up = link.link_up();
    const std::uint32_t losses = link.stats().link_losses;
    bool motion_allowed = false;
    switch (r.k) {
      case fuzz::script::kind::bytes:
        for (std::size_t off = 0; off + fuzz::can_record_size <= r.size; off += fuzz::can_record_size) {
          port.incoming.push_back(fuzz::can_record(r.data + off));
        }
        (void)link.receive();
        break;
      case fuzz::script::kind::advance:
        clock.advance(r.advance_ms);
        (void)link.receive();
        break;
      case fuzz::script::kind::action:
        switch (r.action) {
          case 0: {
            const auto v = static_cast<std::int16_t>(s.u16());
            const auto w = static_cast<std::int16_t>(s.u16());
            const std::uint32_t motor_before = link.stats().motor_frames;
            const core::status st = link.motor().set_velocity({v, w});
            if (!link.link_up()) {
              check(st == core::status::link_down, "set_velocity accepted while the link is down");
              check(link.stats().motor_frames == motor_before, "set_velocity sent a motor_cmd while the link is down");
            }
            motion_allowed = link.link_up();
            break;
          }
          case 1:
            (void)link.motor().stop();
            break;
          case 2: {
            const core::status st = link.send_action(static_cast<core::action>(s.u8() % core::action_count));
            if (!link.link_up()) check(st == core::status::link_down, "send_action accepted while the link is down");
            motion_allowed = link.link_up();
            break;
          }
          case 3: {
            for (std::uint8_t d = 0; d < link.sonar().channel_count(); ++d) {
              const core::result<hal::sonar_reading> rd = link.sonar().read(d);
              check(rd.ok() == link.link_up(), "sonar read and link state disagree");
              if (rd.ok()) check(rd.value().age_ms < link.config().link_timeout_ms, "sonar reading older than the timeout");
            }
            const core::result<hal::bump_state> b = link.bump().read();
            check(b.ok() == link.link_up(), "bump read and link state disagree");
            break;
          }
          case 4:
            port.poll_reply = port.poll_reply == core::status::ok ? core::status::bus_error : core::status::ok;
            break;
          case 5:
            port.send_reply = port.send_reply == core::status::ok ? core::status::bus_error : core::status::ok;
            break;
          case 6: {
            const core::result<std::uint8_t> w = link.wait_sensors(s.u8());
            check(w.ok() || w.error() == core::status::timeout || w.error() == core::status::link_down ||
                      w.error() == core::status::bus_error,
                  "wait_sensors returned an undocumented status");
            break;
          }
          default:
            (void)link.receive();
            break;
        }
        break;
      case fuzz::script::kind::end:
        break;
    }
    sent.scan(port.sent);
    if (sent.motion) check(motion_allowed, "motion sent outside a motor command while the link is up");
    if (link.stats().link_losses != losses) {
      check(was_up && !link.link_up(), "a link loss counted without the link going down");
      if (port.send_reply == core::status::ok) {
        check(sent.stop_lost && sent.zero_motor, "a link loss without a stop frame and a zero motor_cmd");
      }
    }
    if (link.link_up()) {
      check(hal::elapsed_ms(link.sensors_ms(), clock.now_ms()) < link.config().link_timeout_ms,
            "link up with a sensor set older than the timeout");
    }
    const can::link_stats& st = link.stats();
    check(st.link_losses <= st.link_ups, "more link losses than link ups");
  }
  if (fuzz::tracing()) {
    const can::link_stats& st = link.stats();
    std::fprintf(stderr, "can_link: %s, sets %u, ups %u, losses %u, motor frames %u, rejected %u\n",
                 link.link_up() ? "up" : "down", st.sensor_sets, st.link_ups, st.link_losses, st.motor_frames,
                 st.rx.rejected());
  }
  return 0;
}
