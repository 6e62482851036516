// Fuzz target: the simulator's PSOS server (sim/psos) fed fuzzed client
// bytes, in chunks and clock steps. The first input byte picks the server
// configuration (bit 0: lock-step; bits 1..3: readings per SIP); the rest
// is the script of fuzz_util.hpp. Actions (tag 0xF0 + n):
//   0 reset_session() (a new TCP client)
//   1 the stream fails (link_down) / works again (toggles)
//   2 the stream accepts at most (argument byte) bytes per write (0: all)
//   3+ poll() only
// Checks beyond "no crash": what the server writes is well-formed PSOS and
// every SIP in it decodes as a Pioneer 1 SIP (while the stream never
// failed); the setpoint stays within 400 mm/s and 100 deg/s; no SIP goes
// out in the wait state; the watchdog stops the robot after watchdog_ms
// without a packet; the simulated pose stays finite.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>

#include "fakes/fake_hal.hpp"
#include "fuzz_util.hpp"
#include "rprime/psos/parser.hpp"
#include "rprime/psos/sip.hpp"
#include "rprime/sim/psos_server.hpp"
#include "rprime/sim/simulator.hpp"
#include "sim_room.hpp"

namespace {

using namespace rprime;
using rprime::fuzz::check;

// A 6 m x 4 m room with a pillar: cheap to build, and the robot can reach
// a wall within a few seconds of fuzzed driving.
sim::world room() {
  sim::world w = fuzz::walled_room("fuzz-room", 6000, 4000);
  (void)w.add_circle({{4500, 2000}, 300});
  return w;
}

struct wire_watch {
  psos::parser p;
  std::size_t seen = 0;
  std::uint32_t sips = 0;

  void scan(const std::vector<std::uint8_t>& sent, bool strict) {
    for (; seen < sent.size(); ++seen) {
      if (p.feed(sent[seen])) on(p.packet(), strict);
      while (p.next()) on(p.packet(), strict);
    }
    if (strict) check(p.stats().rejected() == 0 && p.stats().junk_bytes == 0, "the server wrote malformed PSOS bytes");
  }
  void on(const psos::packet_view& v, bool strict) {
    if (!psos::is_sip_type(v.type)) return;
    ++sips;
    psos::sip s;
    const core::status st = psos::decode_sip(v, psos::pioneer1, s);
    if (strict) check(st == core::status::ok, "the server sent a SIP that does not decode as a Pioneer 1 SIP");
  }
};

}  // namespace

// NOLINTNEXTLINE(readability-identifier-naming): the entry point libFuzzer calls
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::uint8_t mode = data[0];
  fakes::manual_clock clock(5000);
  fakes::fake_byte_stream stream;
  // Built once (its free-space grid costs milliseconds); reset() makes
  // every input start from the same state.
  static sim::simulator world(room(), sim::robot_config{}, 11);
  world.reset(11);
  (void)world.set_pose(2000, 2000, 0.3);
  sim::psos_server_config cfg;
  cfg.lockstep = (mode & 1) != 0;
  cfg.readings_per_sip = static_cast<std::uint8_t>(((mode >> 1) & 7) + 1);
  sim::psos_server server(stream, world, clock, cfg);
  wire_watch wire;
  bool ever_failed = false;
  bool failing = false;
  hal::millis last_packet_ms = clock.now_ms();

  fuzz::script s(data + 1, size - 1);
  for (;;) {
    const fuzz::script::record r = s.next();
    if (r.k == fuzz::script::kind::end) break;
    const sim::psos_server_state before = server.state();
    const std::uint32_t opens = server.stats().opens;
    const std::uint32_t packets = server.stats().packets;
    const std::uint32_t sips_before = wire.sips;
    switch (r.k) {
      case fuzz::script::kind::bytes:
        stream.incoming.insert(stream.incoming.end(), r.data, r.data + r.size);
        server.poll();
        break;
      case fuzz::script::kind::advance:
        clock.advance(r.advance_ms);
        server.poll();
        break;
      case fuzz::script::kind::action:
        switch (r.action) {
          case 0:
            server.reset_session();
            check(server.state() == sim::psos_server_state::wait, "reset_session() did not return to wait");
            check(world.commanded() == hal::velocity{}, "reset_session() left the robot moving");
            break;
          case 1:
            failing = !failing;
            ever_failed = ever_failed || failing;
            stream.closed = failing;
            break;
          case 2: {
            const std::uint8_t n = s.u8();
            stream.write_capacity = n == 0 ? static_cast<std::size_t>(-1) : n;
            break;
          }
          default:
            server.poll();
            break;
        }
        break;
      case fuzz::script::kind::end:
        break;
    }
    if (server.stats().packets != packets) last_packet_ms = clock.now_ms();
    wire.scan(stream.sent, !ever_failed);

    const hal::velocity sp = server.setpoint();
    check(sp.v_mm_s >= -400 && sp.v_mm_s <= 400 && sp.omega_deg_s >= -100 && sp.omega_deg_s <= 100,
          "server setpoint beyond 400 mm/s / 100 deg/s");
    const hal::velocity cmd = world.commanded();
    check(cmd.v_mm_s >= -400 && cmd.v_mm_s <= 400 && cmd.omega_deg_s >= -100 && cmd.omega_deg_s <= 100,
          "simulator commanded beyond 400 mm/s / 100 deg/s");
    if (before == sim::psos_server_state::wait && server.state() == sim::psos_server_state::wait &&
        server.stats().opens == opens) {
      check(wire.sips == sips_before, "a SIP went out in the wait state");
    }
    if (server.state() == sim::psos_server_state::open &&
        hal::elapsed_ms(last_packet_ms, clock.now_ms()) >= cfg.watchdog_ms && r.k != fuzz::script::kind::action) {
      check(server.watchdog_stopped() && world.commanded() == hal::velocity{},
            "the watchdog did not stop the robot after watchdog_ms without a packet");
    }
    const sim::pose p = world.get_pose();
    check(std::isfinite(p.x_mm) && std::isfinite(p.y_mm) && std::isfinite(p.theta_rad), "simulated pose not finite");
  }
  if (fuzz::tracing()) {
    const sim::psos_server_stats& st = server.stats();
    std::fprintf(stderr, "psos_server: %s, packets %u, opens %u, SIPs %u, motion %u, watchdog stops %u\n",
                 server.state() == sim::psos_server_state::open ? "open" : "wait", st.packets, st.opens, st.sips,
                 st.motion_commands, st.watchdog_stops);
  }
  return 0;
}
