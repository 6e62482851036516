// CAN benchmarks. Host-only codec work (encode/decode, a full sensor set
// through the assembler), and, where the kernel has CAN (run it in the VM:
// tests/vcan/bench-vcan), the SocketCAN port on vcan0:
//   BM_vcan_frames            frames/s from one socket to another through the kernel
//   BM_vcan_sensor_to_motor   a robot thread sends a sensor set; the real
//                             controller (can::robot + control loop + R'
//                             step) answers with a motor_cmd. Latency from
//                             the last sensor frame sent to the motor frame
//                             received: median and p99 (us) as counters.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <thread>
#include <vector>

#include "rprime/can/robot.hpp"
#include "rprime/can/sensor_assembler.hpp"
#include "rprime/can/socketcan_port.hpp"
#include "rprime/control/loop.hpp"
#include "rprime/core/controller.hpp"
#include "rprime/posix/steady_clock.hpp"

using namespace rprime;
using namespace rprime::can;

namespace {

const char* iface() {
  const char* e = std::getenv("RPRIME_VCAN_IFACE");
  return e != nullptr && e[0] != '\0' ? e : "vcan0";
}

std::vector<hal::can_frame> sensor_frames(std::uint8_t cycle) {
  std::vector<hal::can_frame> out;
  for (std::uint8_t part = 0; part < sonar_frame_count; ++part) {
    sonar_msg m;
    m.part = part;
    m.cycle = cycle;
    m.valid_bits = part == 2 ? 1 : 7;
    for (std::uint8_t i = 0; i < m.count(); ++i) m.range_mm[i] = static_cast<std::uint16_t>(800 + 300 * part + 50 * i);
    out.push_back(encode(m).value());
  }
  bump_msg b;
  b.cycle = cycle;
  out.push_back(encode(b).value());
  return out;
}

void BM_encode_motor_cmd(benchmark::State& st) {
  std::uint8_t c = 0;
  for (auto _ : st) benchmark::DoNotOptimize(encode(velocity_command(250, -60, c++)));
  st.SetItemsProcessed(st.iterations());
}
BENCHMARK(BM_encode_motor_cmd);

void BM_decode_sonar(benchmark::State& st) {
  const hal::can_frame f = sensor_frames(3)[0];
  for (auto _ : st) benchmark::DoNotOptimize(decode(f));
  st.SetItemsProcessed(st.iterations());
}
BENCHMARK(BM_decode_sonar);

void BM_assemble_sensor_set(benchmark::State& st) {
  std::vector<std::vector<hal::can_frame>> sets;
  sets.reserve(256);
  for (int c = 0; c < 256; ++c) sets.push_back(sensor_frames(static_cast<std::uint8_t>(c)));
  sensor_assembler a;
  rx_counters rx;
  std::size_t k = 0;
  hal::millis now_ms = 0;  // each set arrives one 100 ms period after the last
  for (auto _ : st) {
    for (const auto& f : sets[k]) {
      const auto d = decode(f);
      if (d.value().k == kind::bump) {
        benchmark::DoNotOptimize(a.feed(d.value().bump, now_ms, rx));
      } else {
        benchmark::DoNotOptimize(a.feed(d.value().sonar, now_ms, rx));
      }
    }
    k = (k + 1) & 255;
    now_ms += 100;
  }
  st.SetItemsProcessed(st.iterations());
}
BENCHMARK(BM_assemble_sensor_set);

bool open_or_skip(benchmark::State& st, socketcan_port& p, node as) {
  if (p.open_as(as, iface()) == core::status::ok) return true;
  st.SkipWithError(p.error_message());
  return false;
}

void BM_vcan_frames(benchmark::State& st) {
  socketcan_port tx, rx;
  if (!open_or_skip(st, tx, node::controller) || !open_or_skip(st, rx, node::controller)) return;
  const std::vector<hal::can_frame> frames = sensor_frames(1);  // robot frames: rx's filters pass them
  core::fixed_ring<hal::can_frame, 64> ring;
  constexpr std::size_t burst = 32;
  std::size_t received = 0;
  for (auto _ : st) {
    std::size_t sent = 0;
    while (sent < burst) {
      if (tx.send(frames[sent % frames.size()]) == core::status::ok) {
        ++sent;
      } else {
        (void)rx.poll(ring, 0);  // queue full: let the receiver drain
        received += ring.size();
        ring.clear();
      }
    }
    while (received < burst) {
      const auto got = rx.poll(ring, 100);
      if (!got.ok() || got.value() == 0) break;
      received += ring.size();
      ring.clear();
    }
    received -= burst;
  }
  st.SetItemsProcessed(static_cast<std::int64_t>(st.iterations() * burst));
  st.counters["frames/s"] = benchmark::Counter(static_cast<double>(st.iterations() * burst), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_vcan_frames)->UseRealTime();

void BM_vcan_sensor_to_motor(benchmark::State& st) {
  socketcan_port robot, ctrl_port;
  if (!open_or_skip(st, robot, node::robot) || !open_or_skip(st, ctrl_port, node::controller)) return;
  posix::steady_clock clock;
  can::robot link(ctrl_port, clock);
  core::paper_controller ctrl;
  control::loop<core::paper_controller> loop(ctrl, link.sonar(), link.bump(), link.motor(), clock);
  std::atomic<bool> done{false};
  // The controller: wait for a set, one learning step, drive.
  std::thread controller([&] {
    while (!done.load()) {
      if (link.wait_sensors(20).ok()) (void)loop.tick_learn();
    }
  });
  std::vector<double> us;
  std::uint8_t cycle = 0;
  core::fixed_ring<hal::can_frame, 32> ring;
  for (auto _ : st) {
    ++cycle;
    const auto frames = sensor_frames(cycle);
    for (const auto& f : frames) {
      while (robot.send(f) == core::status::would_block) {
      }
    }
    const auto t0 = std::chrono::steady_clock::now();
    bool answered = false;
    while (!answered) {
      const auto got = robot.poll(ring, 200);
      if (!got.ok() || got.value() == 0) break;
      hal::can_frame f;
      while (ring.pop(f)) {
        const auto d = decode(f);
        if (d.ok() && d.value().k == kind::motor_cmd && d.value().motor.cycle == cycle) answered = true;
      }
    }
    const auto t1 = std::chrono::steady_clock::now();
    if (!answered) {
      st.SkipWithError("no motor_cmd answered a sensor set within 200 ms");
      break;
    }
    us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
  }
  done = true;
  controller.join();
  if (us.empty()) return;
  std::sort(us.begin(), us.end());
  st.counters["median_us"] = us[us.size() / 2];
  st.counters["p99_us"] = us[std::min(us.size() - 1, us.size() * 99 / 100)];
  st.counters["max_us"] = us.back();
  st.counters["steps"] = static_cast<double>(loop.counters().steps);
}
BENCHMARK(BM_vcan_sensor_to_motor)->UseRealTime()->Iterations(2000);

}  // namespace

BENCHMARK_MAIN();
