// Memory a large ARIA map costs, per wall segment: the parsed world, the
// simulator built on it (free space, spatial grid, its copy of the world)
// and the world.json text a run folder gets. The map is the densest legal
// one: 8-byte lines ("3 1 3 2"), so a file of B bytes holds about B / 8
// segments. Heap bytes are glibc's mallinfo2 (in use, not freed);
// peak is the process's resident high-water mark (VmHWM, reset before
// each phase), beyond the resident size before it.
//   cmake --preset release && cmake --build --preset release --target map_memory_bench
//   build/release/bench/map_memory_bench
#include <benchmark/benchmark.h>
#include <malloc.h>

#include <cstdio>
#include <fstream>
#include <string>

#include "rprime/sim/loader.hpp"
#include "rprime/sim/simulator.hpp"
#include "rprime/view/json.hpp"

namespace {

using namespace rprime::sim;

double heap_bytes() {
  const struct mallinfo2 m = mallinfo2();
  return static_cast<double>(m.uordblks + m.hblkhd);
}

// "VmHWM:" or "VmRSS:" of /proc/self/status, bytes.
double status_bytes(const char* key) {
  std::ifstream in("/proc/self/status");
  std::string k;
  double kb = 0;
  while (in >> k) {
    if (k == key) {
      in >> kb;
      return kb * 1024.0;
    }
    in.ignore(1 << 20, '\n');
  }
  return 0;
}

// Starts a peak measurement: the high-water mark drops to the current size.
double reset_peak() {
  std::ofstream("/proc/self/clear_refs") << "5";
  return status_bytes("VmRSS:");
}

// A 100 m square room, a RobotHome in the middle and n 1 mm ticks in a
// corner, one 8-byte line each.
std::string dense_map(std::size_t n) {
  std::string t = "2D-Map\nCairn: RobotHome 50000 50000 0\nLINES\n";
  t += "0 0 100000 0\n100000 0 100000 100000\n100000 100000 0 100000\n0 100000 0 0\n";
  t.reserve(t.size() + n * 8);
  for (std::size_t i = 0; i < n; ++i) {
    const char d = static_cast<char>('0' + i % 10);
    t += d;
    t += " 1 ";
    t += d;
    t += " 2\n";
  }
  return t;
}

void bm_map_memory(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const std::string text = dense_map(n);
  const double segs = static_cast<double>(n + 4);
  for (auto _ : state) {
    double rss = reset_peak();
    const double h0 = heap_bytes();
    world w = parse_map(text, "dense.map").value();
    const double h_world = heap_bytes();
    state.counters["parse_peak_B_per_seg"] = (status_bytes("VmHWM:") - rss) / segs;
    state.counters["world_B_per_seg"] = (h_world - h0) / segs;

    rss = reset_peak();
    const double h1 = heap_bytes();
    {
      const simulator sim(w, robot_config{}, 1);
      state.counters["sim_B_per_seg"] = (heap_bytes() - h1) / segs;
      state.counters["sim_peak_B_per_seg"] = (status_bytes("VmHWM:") - rss) / segs;
    }

    rss = reset_peak();
    const std::string json = rprime::view::world_json(w).dump();
    state.counters["json_peak_B_per_seg"] = (status_bytes("VmHWM:") - rss) / segs;
    state.counters["json_text_B_per_seg"] = static_cast<double>(json.size()) / segs;
    benchmark::DoNotOptimize(json.data());
  }
  state.counters["segments"] = segs;
}

}  // namespace

BENCHMARK(bm_map_memory)->Arg(1 << 20)->Arg(1 << 21)->Iterations(1)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
