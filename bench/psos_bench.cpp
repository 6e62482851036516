// PSOS numbers: parser throughput (MB/s), SIP decode rate, and the latency
// from a SIP's last byte written on a PTY to the controller's next motion
// command arriving back (median and p99, controller = core + control loop
// + PSOS backend in its own thread).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

#include "rprime/control/loop.hpp"
#include "rprime/core/controller.hpp"
#include "rprime/posix/serial_port.hpp"
#include "rprime/posix/steady_clock.hpp"
#include "rprime/psos/backend.hpp"
#include "rprime/psos/commands.hpp"
#include "rprime/psos/parser.hpp"
#include "rprime/psos/sip.hpp"

using namespace rprime;

namespace {

psos::frame full_sip(std::uint16_t seed) {
  psos::sip_raw s;
  s.type = psos::sip_moving;
  s.x = seed;
  s.th = 100;
  s.left = 40;
  s.right = 44;
  s.battery_dv = 125;
  s.reading_count = 7;
  for (std::uint8_t i = 0; i < 7; ++i) s.readings[i] = {i, static_cast<std::uint16_t>(5000 + 100 * i + seed % 7)};
  return psos::encode_sip(s).value();
}

std::vector<std::uint8_t> sip_stream(std::size_t count) {
  std::vector<std::uint8_t> b;
  for (std::size_t i = 0; i < count; ++i) {
    const psos::frame f = full_sip(static_cast<std::uint16_t>(i));
    b.insert(b.end(), f.data(), f.data() + f.size());
    if (i % 5 == 0) b.push_back(0x55);  // some junk
  }
  return b;
}

void parser_throughput(benchmark::State& state) {
  const auto bytes = sip_stream(4096);
  psos::parser p;
  std::size_t packets = 0;
  for (auto _ : state) {
    for (const auto b : bytes) {
      for (bool got = p.feed(b); got; got = p.next()) ++packets;
    }
    benchmark::DoNotOptimize(packets);
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * bytes.size()));
  state.counters["packets"] = static_cast<double>(packets);
}
BENCHMARK(parser_throughput);

void sip_decode(benchmark::State& state) {
  const psos::frame f = full_sip(123);
  psos::sip s;
  for (auto _ : state) {
    benchmark::DoNotOptimize(psos::decode_sip(f.view(), psos::pioneer1, s));
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(sip_decode);

// The robot end of the PTY: reads until a packet of `type` arrives.
bool await_packet(posix::pty_pair& robot, psos::parser& p, std::uint8_t type, int timeout_ms) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  std::uint8_t buf[64];
  while (std::chrono::steady_clock::now() < end) {
    const auto r = robot.read(buf, sizeof buf);
    if (!r.ok()) return false;
    for (std::size_t i = 0; i < r.value(); ++i) {
      for (bool got = p.feed(buf[i]); got; got = p.next()) {
        if (p.packet().type == type) return true;
      }
    }
    if (r.value() == 0) {
      const int fd = robot.fd();
      (void)posix::wait_readable(&fd, 1, 1);
    }
  }
  return false;
}

void write_all(posix::pty_pair& robot, const psos::frame& f) {
  std::size_t off = 0;
  while (off < f.size()) {
    const auto w = robot.write(f.data() + off, f.size() - off);
    if (!w.ok()) return;
    off += w.value();
  }
}

void sip_to_motion_latency_pty(benchmark::State& state) {
  posix::pty_pair robot;
  if (robot.open() != core::status::ok) {
    state.SkipWithError("cannot open a pty");
    return;
  }
  posix::steady_clock clock;
  posix::serial_port port;
  if (port.open(robot.slave_path()) != core::status::ok) {
    state.SkipWithError("cannot open the pty slave");
    return;
  }
  psos::robot bot(port, clock);
  core::paper_controller ctrl;
  control::loop<core::paper_controller> loop(ctrl, bot.sonar(), bot.bump(), bot.motor(), clock);
  std::atomic<bool> stop{false};
  std::thread controller([&] {
    bot.link().start();
    while (!stop.load()) {
      const int fd = port.fd();
      (void)posix::wait_readable(&fd, 1, 5);
      if (bot.link().poll().sip) (void)loop.tick_learn();
    }
  });

  // Handshake, as the robot.
  psos::parser p;
  bool ok = await_packet(robot, p, 0, 2000);
  if (ok) write_all(robot, psos::pulse());
  ok = ok && await_packet(robot, p, 1, 2000);
  if (ok) write_all(robot, psos::open());
  ok = ok && await_packet(robot, p, 2, 2000);
  if (ok) {
    const std::uint8_t id[] = {'b', 0, 'P', 'i', 'o', 'n', 'e', 'e', 'r', 0, 'p', 's', 'o', 's', '1', 'm', 0};
    write_all(robot, psos::frame::make(2, id, sizeof id).value());
  }
  ok = ok && await_packet(robot, p, 1, 2000);  // OPEN
  if (!ok) {
    stop = true;
    controller.join();
    state.SkipWithError("handshake failed");
    return;
  }

  std::vector<double> us;
  std::uint16_t n = 0;
  for (auto _ : state) {
    const psos::frame sip = full_sip(n++);
    write_all(robot, sip);
    const auto t0 = std::chrono::steady_clock::now();
    if (!await_packet(robot, p, 21, 1000)) {  // RVEL follows VEL in one write
      state.SkipWithError("no motion command");
      break;
    }
    const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    state.SetIterationTime(dt);
    us.push_back(dt * 1e6);
  }
  stop = true;
  controller.join();
  if (!us.empty()) {
    std::sort(us.begin(), us.end());
    state.counters["median_us"] = us[us.size() / 2];
    state.counters["p99_us"] = us[std::min(us.size() - 1, us.size() * 99 / 100)];
    state.counters["max_us"] = us.back();
  }
}
BENCHMARK(sip_to_motion_latency_pty)->UseManualTime()->Iterations(2000)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
