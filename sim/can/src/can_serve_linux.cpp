#include "rprime/sim/can_serve.hpp"

#include <chrono>
#include <thread>

#include "rprime/can/socketcan_port.hpp"
#include "rprime/posix/steady_clock.hpp"

namespace rprime::sim {
namespace {

void write_trace(std::FILE* f, const can_robot& r, hal::millis wall_ms) {
  if (f == nullptr) return;
  const sonar_scan& s = r.last_scan();
  const pose p = r.sim().get_pose();
  std::fprintf(f, "%u,%u,%llu,%.1f,%.1f,%.5f", unsigned{r.cycle()}, wall_ms,
               static_cast<unsigned long long>(r.sim().time_ms()), p.x_mm, p.y_mm,
               p.theta_rad);
  for (std::size_t i = 0; i < 7; ++i) std::fprintf(f, ",%u", i < s.count ? unsigned{s.range_mm[i]} : 0u);
  std::fprintf(f, ",%u,%d,%u\n", unsigned{s.valid_mask} & 0x7Fu, r.sim().bumped() ? 1 : 0,
               static_cast<unsigned>(r.state()));
  std::fflush(f);  // readers follow the trace live
}

}  // namespace

posix::result<void> serve_can(simulator& sim, const can_serve_options& o, const volatile std::sig_atomic_t* stop_flag) {
  can::socketcan_port port;
  if (port.open_as(can::node::robot, o.iface.c_str()) != core::status::ok) {
    return posix::error{std::string(port.error_message())};  // a copy: the port dies here
  }
  std::FILE* trace = nullptr;
  if (!o.trace_csv.empty()) {
    trace = std::fopen(o.trace_csv.c_str(), "w");
    if (trace == nullptr) return posix::error{o.trace_csv + ": cannot write the trace file"};
    std::fprintf(trace, "cycle,wall_ms,sim_ms,x_mm,y_mm,theta_rad,range0,range1,range2,range3,range4,range5,"
                        "range6,valid_mask,bump,state\n");
  }
  posix::steady_clock clock;
  can_robot robot(sim, port, clock, o.robot);
  if (o.log != nullptr) {
    std::fprintf(o.log, "rprime-sim: CAN robot on %s, %s, period %u ms, watchdog %u ms\n", o.iface.c_str(),
                 o.robot.pacing == can_pacing::lockstep ? "lock-step" : "real time", o.robot.period_ms,
                 o.robot.watchdog_ms);
    std::fflush(o.log);
  }
  core::status last_error = core::status::ok;
  auto report = [&](core::status s) {
    if (s == core::status::ok || s == core::status::timeout) {
      last_error = core::status::ok;
      return;
    }
    if (s != last_error && o.log != nullptr) {
      std::fprintf(o.log, "rprime-sim: %s (%s); carrying on\n", port.error_message(), to_string(s));
      std::fflush(o.log);
    }
    last_error = s;
    if (s != core::status::would_block) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  };
  report(robot.start());
  write_trace(trace, robot, clock.now_ms());
  std::uint64_t cycles = 1;
  const hal::millis started = clock.now_ms();
  while ((stop_flag == nullptr || *stop_flag == 0) && (o.max_cycles == 0 || cycles < o.max_cycles) &&
         (o.duration_ms == 0 || hal::elapsed_ms(started, clock.now_ms()) < o.duration_ms)) {
    const std::uint32_t before = robot.stats().cycles;
    const core::status s = robot.run(50);
    report(s);
    if (robot.stats().cycles != before) {
      ++cycles;
      write_trace(trace, robot, clock.now_ms());
    }
  }
  (void)robot.poll(0);
  if (trace != nullptr) std::fclose(trace);
  const can_robot_stats& st = robot.stats();
  if (o.log != nullptr) {
    std::fprintf(o.log,
                 "rprime-sim: %u cycles, %u motor frames, %u stops, %u watchdog stops, %u collisions; rx %u "
                 "frames, %u rejected, %u error frames (%u bus-off), %u tx failures\n",
                 st.cycles, st.motor_frames, st.stop_frames, st.watchdog_stops, st.collisions, st.rx.frames,
                 st.rx.rejected(), st.rx.error_frames, st.rx.bus_off, st.tx_failures);
  }
  return {};
}

}  // namespace rprime::sim
