// Simulator speed: control steps per second (sense 7 discs x N rays, choose
// a reactive action, advance 100 ms), per shipped world, and how it grows
// with the number of wall segments and of rays per cone.
//   cmake --preset release && cmake --build --preset release --target sim_bench
//   build/release/bench/sim_bench
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "rprime/sim/loader.hpp"
#include "rprime/sim/simulator.hpp"

namespace {

using namespace rprime::sim;

world must_open(const char* name) {
  auto w = open_world(name);
  if (!w.ok()) {
    std::fprintf(stderr, "sim_bench: %s\n", w.error().to_string().c_str());
    std::exit(1);
  }
  return std::move(w).value();
}

// One control step as the trainer runs it.
void step(simulator& sim) {
  const sonar_scan s = sim.sense();
  const std::uint16_t front = std::min({s.range_mm[2], s.range_mm[3], s.range_mm[4]});
  sim.command(sim.bumped() ? rprime::core::action::backward
              : front < 600 ? rprime::core::action::spin_left
                            : rprime::core::action::forward);
  benchmark::DoNotOptimize(sim.advance(100));
}

void run_steps(benchmark::State& state, simulator& sim) {
  for (auto _ : state) step(sim);
  state.SetItemsProcessed(state.iterations());
  state.counters["segments"] = static_cast<double>(sim.get_world().edges().size());
  state.counters["rays"] = sim.sonar().rays;
}

void bm_world(benchmark::State& state, const char* name) {
  simulator sim(must_open(name), robot_config{}, 1);
  run_steps(state, sim);
}

// A 20 x 20 m room with n - 4 extra short walls scattered by a fixed seed.
world scattered(int n) {
  world w;
  const vec2 c[4] = {{0, 0}, {20000, 0}, {20000, 20000}, {0, 20000}};
  for (int i = 0; i < 4; ++i) (void)w.add_segment({c[i], c[(i + 1) % 4]});
  rng r(12345);
  for (int i = 4; i < n; ++i) {
    const vec2 a{r.uniform(500, 19500), r.uniform(500, 19500)};
    const vec2 d = direction(r.uniform(-pi, pi)) * r.uniform(200, 600);
    (void)w.add_segment({a, a + d});
  }
  return w;
}

void bm_segments(benchmark::State& state) {
  simulator sim(scattered(static_cast<int>(state.range(0))), robot_config{}, 1);
  run_steps(state, sim);
}

void bm_rays(benchmark::State& state) {
  robot_config r;
  r.sonar.rays = static_cast<std::uint8_t>(state.range(0));
  simulator sim(must_open("corridor"), r, 1);
  run_steps(state, sim);
}

void bm_sense_only(benchmark::State& state) {
  simulator sim(must_open("corridor"), robot_config{}, 1);
  for (auto _ : state) benchmark::DoNotOptimize(sim.sense());
  state.SetItemsProcessed(state.iterations());
}

void bm_advance_only(benchmark::State& state) {
  simulator sim(must_open("corridor"), robot_config{}, 1);
  sim.command(rprime::hal::velocity{0, 60});
  for (auto _ : state) benchmark::DoNotOptimize(sim.advance(100));
  state.SetItemsProcessed(state.iterations());
}

}  // namespace

BENCHMARK_CAPTURE(bm_world, corridor, "corridor");
BENCHMARK_CAPTURE(bm_world, cluttered, "cluttered");
BENCHMARK_CAPTURE(bm_world, people, "people");
BENCHMARK_CAPTURE(bm_world, validation, "validation");
BENCHMARK_CAPTURE(bm_world, lab_map, "lab");
BENCHMARK(bm_segments)->Arg(10)->Arg(100)->Arg(1000);
BENCHMARK(bm_rays)->Arg(1)->Arg(3)->Arg(5)->Arg(9)->Arg(15);
BENCHMARK(bm_sense_only);
BENCHMARK(bm_advance_only);

BENCHMARK_MAIN();
