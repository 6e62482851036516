// Fuzz target: the simulator as a CAN robot (sim/can can_robot), fed
// fuzzed controller frames on a fake port, with the script of
// fuzz_util.hpp (a bytes record holds 12-byte frame records,
// can_record.hpp). The first input byte picks the pacing (bit 0:
// lock-step). Actions (0xF0 + n):
//   0 the port's poll fails with bus_error / works again (toggles)
//   1 the port's send fails with bus_error / works again (toggles)
//   2+ poll(0), then a cycle if one is due
// After every record: poll(0), and step_and_publish() when a cycle is due.
// Checks beyond "no crash": every frame the robot sends decodes and is a
// robot frame; the simulator's command stays within the robot's limits;
// no motor_cmd for watchdog_ms while driving stops the robot; a stop
// frame stops it; the pose stays finite.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>

#include "can_record.hpp"
#include "fakes/fake_hal.hpp"
#include "fuzz_util.hpp"
#include "rprime/can/messages.hpp"
#include "rprime/sim/can_robot.hpp"
#include "rprime/sim/simulator.hpp"
#include "sim_room.hpp"

namespace {

using namespace rprime;
using rprime::fuzz::check;

}  // namespace

// NOLINTNEXTLINE(readability-identifier-naming): the entry point libFuzzer calls
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  fakes::manual_clock clock(100);
  fakes::fake_can_port port;
  // Built once: reset per input.
  static sim::simulator world(fuzz::walled_room("fuzz-room", 6000, 4000), sim::robot_config{}, 9);
  world.reset(9);
  (void)world.set_pose(2000, 2000, 0);
  sim::can_robot_config cfg;
  cfg.pacing = (data[0] & 1) != 0 ? sim::can_pacing::lockstep : sim::can_pacing::realtime;
  sim::can_robot robot(world, port, clock, cfg);
  (void)robot.start();
  std::size_t seen = 0;
  hal::millis last_motor_ms = clock.now_ms();
  const sim::robot_config& rc = world.robot();

  fuzz::script s(data + 1, size - 1);
  for (;;) {
    const fuzz::script::record r = s.next();
    if (r.k == fuzz::script::kind::end) break;
    const std::uint32_t motors = robot.stats().motor_frames;
    const std::uint32_t stops = robot.stats().stop_frames;
    switch (r.k) {
      case fuzz::script::kind::bytes:
        for (std::size_t off = 0; off + fuzz::can_record_size <= r.size; off += fuzz::can_record_size) {
          port.incoming.push_back(fuzz::can_record(r.data + off));
        }
        break;
      case fuzz::script::kind::advance:
        clock.advance(r.advance_ms);
        break;
      case fuzz::script::kind::action:
        if (r.action == 0) port.poll_reply = port.poll_reply == core::status::ok ? core::status::bus_error : core::status::ok;
        if (r.action == 1) port.send_reply = port.send_reply == core::status::ok ? core::status::bus_error : core::status::ok;
        break;
      case fuzz::script::kind::end:
        break;
    }
    (void)robot.poll(0);
    if (robot.stats().motor_frames != motors) last_motor_ms = clock.now_ms();
    if (robot.stats().stop_frames != stops && robot.stats().motor_frames == motors) {
      check(world.commanded() == hal::velocity{} && robot.state() == can::robot_state::stopped,
            "a stop frame did not stop the robot");
    }
    if (robot.cycle_due()) (void)robot.step_and_publish();

    for (; seen < port.sent.size(); ++seen) {
      const core::result<can::message> m = can::decode(port.sent[seen]);
      check(m.ok(), "the robot sent a frame that does not decode");
      const can::kind k = m.value().k;
      check(k == can::kind::sonar || k == can::kind::bump || k == can::kind::robot_status,
            "the robot sent a controller's frame");
    }
    const hal::velocity cmd = world.commanded();
    check(std::abs(cmd.v_mm_s) <= rc.max_speed_mm_s && std::abs(cmd.omega_deg_s) <= rc.max_turn_deg_s,
          "the simulator's command exceeds the robot's limits");
    if (hal::elapsed_ms(last_motor_ms, clock.now_ms()) >= cfg.watchdog_ms &&
        robot.state() != can::robot_state::idle) {
      check(robot.state() != can::robot_state::driving && cmd == hal::velocity{},
            "no motor_cmd for watchdog_ms and the robot still drives");
    }
    const sim::pose p = world.get_pose();
    check(std::isfinite(p.x_mm) && std::isfinite(p.y_mm) && std::isfinite(p.theta_rad), "simulated pose not finite");
  }
  if (fuzz::tracing()) {
    const sim::can_robot_stats& st = robot.stats();
    std::fprintf(stderr, "can_robot: cycles %u, motor frames %u, stops %u, watchdog stops %u, rejected %u\n", st.cycles,
                 st.motor_frames, st.stop_frames, st.watchdog_stops, st.rx.rejected());
  }
  return 0;
}
