// Variants beyond the paper: the learning step of every variant (crisp and
// interpolated, three and seven signals, pruned to K) over the toy world's
// observations, and the static RAM of each controller type (printed first).
#include <benchmark/benchmark.h>

#include <cstdint>
#include <cstdio>

#include "core/scenario.hpp"
#include "rprime/core/controller.hpp"
#include "rprime/core/interpolating_agent.hpp"

using namespace rprime;
using namespace rprime::core;

namespace {
constexpr int n_obs = 4096;  // a power of two
observation g_obs[n_obs];
observation g_banded[n_obs];  // every reading inside a transition band: 8 / 128 neighbours
paper_controller g_paper;
fuzzy_paper_controller g_fuzzy;
seven_signal_controller g_seven;
fuzzy_seven_controller g_fuzzy_seven;

void fill_observations() {
  test::toy_world w(99);
  for (auto& o : g_obs) {
    o = w.observe();
    w.apply(test::toy_world::teacher(o));
  }
  std::uint32_t x = 12345;
  const band_config b{};
  for (auto& o : g_banded) {
    o = observation{};
    o.valid_mask = 0x7F;
    for (auto& mm : o.range_mm) {
      x = x * 1664525u + 1013904223u;
      const unsigned band = (x >> 24) % 3u;
      const unsigned span = 2u * b.half_width_mm[band] - 1u;  // strictly inside: both degrees > 0
      mm = static_cast<std::uint16_t>(b.boundary_mm[band] - b.half_width_mm[band] + 1u + (x >> 8) % span);
    }
  }
}

template <class C>
void learn_loop(benchmark::State& st, C& c, algorithm algo, std::uint8_t prune, const observation* obs = g_obs) {
  c.reset();
  agent_config cfg;
  cfg.algo = algo;
  cfg.interpolate = true;  // informational for the crisp types
  cfg.prune = prune;
  if (c.configure(cfg) != status::ok) st.SkipWithError("configuration refused");
  int i = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(c.learn_step(obs[i]));
    i = (i + 1) & (n_obs - 1);
  }
  st.SetItemsProcessed(st.iterations());
}

void bm_crisp_three(benchmark::State& st) { learn_loop(st, g_paper, static_cast<algorithm>(st.range(0)), 0); }
BENCHMARK(bm_crisp_three)->DenseRange(0, 5)->ArgName("algo");

void bm_interp_three(benchmark::State& st) { learn_loop(st, g_fuzzy, static_cast<algorithm>(st.range(0)), 0); }
BENCHMARK(bm_interp_three)->DenseRange(0, 5)->ArgName("algo");

void bm_crisp_seven(benchmark::State& st) { learn_loop(st, g_seven, algorithm::rprime, 0); }
BENCHMARK(bm_crisp_seven);

// R' on the seven-signal encoder, interpolated, K = 8, 16, 128 (128 = all).
void bm_interp_seven(benchmark::State& st) {
  learn_loop(st, g_fuzzy_seven, algorithm::rprime, static_cast<std::uint8_t>(st.range(0) == 128 ? 0 : st.range(0)));
}
BENCHMARK(bm_interp_seven)->Arg(8)->Arg(16)->Arg(128)->ArgName("K");

// Worst case: every reading in a band (8 neighbours for three signals, 128 before pruning for seven).
void bm_interp_three_banded(benchmark::State& st) {
  learn_loop(st, g_fuzzy, static_cast<algorithm>(st.range(0)), 0, g_banded);
}
BENCHMARK(bm_interp_three_banded)->DenseRange(0, 5)->ArgName("algo");
void bm_interp_seven_banded(benchmark::State& st) {
  learn_loop(st, g_fuzzy_seven, algorithm::rprime, static_cast<std::uint8_t>(st.range(0) == 128 ? 0 : st.range(0)),
             g_banded);
}
BENCHMARK(bm_interp_seven_banded)->Arg(8)->Arg(16)->Arg(128)->ArgName("K");

// Mean neighbour states per step of the toy-world stream (context for the timings).
template <class C>
double mean_neighbours(C& c, std::uint8_t prune, const observation* obs = g_obs) {
  c.reset();
  agent_config cfg;
  cfg.prune = prune;
  (void)c.configure(cfg);
  std::uint64_t sum = 0;
  for (int i = 0; i < n_obs; ++i) {
    (void)c.learn_step(obs[i]);
    sum += c.neighbour_count();
  }
  return static_cast<double>(sum) / n_obs;
}
}  // namespace

int main(int argc, char** argv) {
  fill_observations();
  std::printf("RAM (static object, bytes; table = states x 4 x 4):\n");
  std::printf("  paper_controller          %7zu  (table %zu)\n", sizeof(paper_controller), std::size_t{65} * 16);
  std::printf("  fuzzy_paper_controller    %7zu  (+2 x 8 neighbours)\n", sizeof(fuzzy_paper_controller));
  std::printf("  seven_signal_controller   %7zu  (table %zu)\n", sizeof(seven_signal_controller),
              std::size_t{16385} * 16);
  std::printf("  fuzzy_seven_controller    %7zu  (+2 x 128 neighbours)\n", sizeof(fuzzy_seven_controller));
  std::printf("mean neighbour states per step (toy world): three %.2f, seven K=8 %.2f, K=16 %.2f, all %.2f\n",
              mean_neighbours(g_fuzzy, 0), mean_neighbours(g_fuzzy_seven, 8), mean_neighbours(g_fuzzy_seven, 16),
              mean_neighbours(g_fuzzy_seven, 0));
  std::printf("banded stream: three %.2f, seven all %.2f\n", mean_neighbours(g_fuzzy, 0, g_banded),
              mean_neighbours(g_fuzzy_seven, 0, g_banded));
  std::printf("algo: 0 r, 1 rprime, 2 q, 3 qprime, 4 diffq, 5 diffqprime\n");
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
