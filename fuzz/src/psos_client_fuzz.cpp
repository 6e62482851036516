// Fuzz target: the PSOS client's connection state machine (hal/psos
// client + HAL backend) fed fuzzed robot bytes, in chunks and clock steps
// (the script format of fuzz_util.hpp). Actions (tag 0xF0 + n):
//   0 motor().set_velocity(v, w)   (two 16-bit arguments)
//   1 motor().stop()
//   2 close(), then start()
//   3 the stream fails (link_down) / works again (toggles)
//   4 the stream accepts at most (argument byte) bytes per write (0: all)
//   5 read every sonar disc and the bumper through the HAL
//   6 send(POLLING with the argument bytes)
//   7+ poll() only
// Checks beyond "no crash": everything the client writes is well-formed
// PSOS (no junk, no bad checksum); a nonzero VEL/RVEL goes out only while
// connected; a link loss on a working stream sends VEL 0 and RVEL 0; the
// HAL refuses motion and readings while not connected; counters add up.
#include <cstddef>
#include <cstdint>

#include "fakes/fake_hal.hpp"
#include "fuzz_util.hpp"
#include "rprime/psos/backend.hpp"
#include "rprime/psos/client.hpp"
#include "rprime/psos/commands.hpp"
#include "rprime/psos/parser.hpp"

namespace {

using namespace rprime;
using rprime::fuzz::check;

// Parses what the client wrote since the last call.
struct wire_watch {
  psos::parser p;
  std::size_t seen = 0;
  bool nonzero_motion = false;  // a VEL/RVEL with a nonzero value in the new bytes
  bool vel0 = false;            // VEL 0 in the new bytes
  bool rvel0 = false;           // RVEL 0 in the new bytes

  void scan(const std::vector<std::uint8_t>& sent) {
    nonzero_motion = vel0 = rvel0 = false;
    for (; seen < sent.size(); ++seen) {
      if (p.feed(sent[seen])) on(p.packet());
      while (p.next()) on(p.packet());
    }
    check(p.stats().rejected() == 0 && p.stats().junk_bytes == 0, "the client wrote malformed PSOS bytes");
  }
  void on(const psos::packet_view& v) {
    const auto c = static_cast<psos::command>(v.type);
    if (c != psos::command::vel && c != psos::command::rvel) return;
    const core::result<std::int32_t> a = psos::decode_int_arg(v);
    check(a.ok(), "the client sent VEL/RVEL without a valid int argument");
    // Pioneer AT limits (the larger profile): the HAL clamps every command.
    check(c == psos::command::vel ? a.value() >= -500 && a.value() <= 500 : a.value() >= -100 && a.value() <= 100,
          "the client sent an unclamped VEL/RVEL");
    if (a.value() != 0) nonzero_motion = true;
    if (a.value() == 0 && c == psos::command::vel) vel0 = true;
    if (a.value() == 0 && c == psos::command::rvel) rvel0 = true;
  }
};

}  // namespace

// NOLINTNEXTLINE(readability-identifier-naming): the entry point libFuzzer calls
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fakes::manual_clock clock(1000);
  fakes::fake_byte_stream stream;
  psos::client_config cfg;  // the defaults rprime uses
  psos::robot bot(stream, clock, cfg);
  psos::client& c = bot.link();
  wire_watch wire;
  bool failing = false;

  c.start();
  wire.scan(stream.sent);
  fuzz::script s(data, size);
  for (;;) {
    const fuzz::script::record r = s.next();
    if (r.k == fuzz::script::kind::end) break;
    bool expect_motion_ok = false;
    psos::poll_events ev;
    switch (r.k) {
      case fuzz::script::kind::bytes:
        stream.incoming.insert(stream.incoming.end(), r.data, r.data + r.size);
        ev = c.poll();
        break;
      case fuzz::script::kind::advance:
        clock.advance(r.advance_ms);
        ev = c.poll();
        break;
      case fuzz::script::kind::action:
        switch (r.action) {
          case 0: {
            const bool was_connected = c.connected();
            const auto v = static_cast<std::int16_t>(s.u16());
            const auto w = static_cast<std::int16_t>(s.u16());
            const std::size_t before = stream.sent.size();
            const core::status st = bot.motor().set_velocity({v, w});
            check(was_connected || st == core::status::link_down, "motor accepted a command while not connected");
            if (st == core::status::link_down) check(stream.sent.size() == before, "motor wrote bytes while not connected");
            expect_motion_ok = was_connected;
            break;
          }
          case 1: {
            const bool was_connected = c.connected();
            const std::size_t before = stream.sent.size();
            const core::status st = bot.motor().stop();
            if (!was_connected) {
              check(st == core::status::link_down && stream.sent.size() == before, "stop() wrote bytes while not connected");
            }
            break;
          }
          case 2:
            (void)c.close();
            check(c.state() == psos::link_state::idle, "close() did not go idle");
            wire.scan(stream.sent);
            check(!wire.nonzero_motion, "close() sent motion");
            c.start();
            break;
          case 3:
            failing = !failing;
            stream.closed = failing;
            break;
          case 4: {
            const std::uint8_t n = s.u8();
            stream.write_capacity = n == 0 ? static_cast<std::size_t>(-1) : n;
            break;
          }
          case 5: {
            hal::sonar& son = bot.sonar();
            for (std::uint8_t d = 0; d < son.channel_count(); ++d) {
              const core::result<hal::sonar_reading> rd = son.read(d);
              check(c.connected() == (rd.error() != core::status::link_down), "sonar read and link state disagree");
              if (rd.ok() && rd.value().valid) {
                check(rd.value().age_ms < 0x80000000u, "sonar reading stamped in the future");
              }
            }
            check(son.read(son.channel_count()).error() == core::status::out_of_range, "sonar read past the last disc");
            const core::result<hal::bump_state> b = bot.bump().read();
            check(c.connected() == b.ok(), "bump read and link state disagree");
            break;
          }
          case 6: {
            std::uint8_t order[8];
            const std::uint8_t n = static_cast<std::uint8_t>(s.u8() % 9);
            for (std::uint8_t i = 0; i < n; ++i) order[i] = s.u8();
            const core::result<psos::frame> f = psos::polling(order, n);
            check(f.ok(), "polling() refused a short order");
            const core::status st = c.send(f.value());
            check(c.connected() || st == core::status::link_down, "send() accepted a frame while not connected");
            break;
          }
          default:
            ev = c.poll();
            break;
        }
        break;
      case fuzz::script::kind::end:
        break;
    }
    wire.scan(stream.sent);
    if (wire.nonzero_motion) {
      check(expect_motion_ok || c.connected(), "nonzero VEL/RVEL written while not connected");
    }
    if (ev.link_lost) {
      check(!c.connected() && c.lost(), "link_lost reported but the client still connected");
      if (!failing && stream.write_capacity == static_cast<std::size_t>(-1)) {
        check(wire.vel0 && wire.rvel0, "link loss without VEL 0 + RVEL 0 on a working stream");
      }
    }
    if (ev.connected) check(c.connected() || ev.link_lost, "connected reported but the client is not connected");
    const psos::client_stats& st = c.stats();
    check(st.link_losses <= st.connects, "more link losses than connects");
    check(c.sip_seq() == st.sips, "sip_seq differs from the SIP count");
  }
  if (fuzz::tracing()) {
    const psos::client_stats& st = c.stats();
    std::fprintf(stderr, "psos_client: state %s, connects %u, SIPs %u, losses %u, sync timeouts %u, motion %u\n",
                 psos::to_string(c.state()), st.connects, st.sips, st.link_losses, st.sync_timeouts, st.motion_commands);
  }
  return 0;
}
