// Core benchmarks: a full controller step (7 readings -> action, learning
// on), the encoder alone, a greedy step, and the policy image. Prints the
// static RAM of the agents first.
#include <benchmark/benchmark.h>

#include <cstdint>
#include <cstdio>

#include "core/scenario.hpp"
#include "rprime/core/controller.hpp"
#include "rprime/core/policy_image.hpp"

using namespace rprime;
using namespace rprime::core;

namespace {
constexpr int n_obs = 4096;  // a power of two
observation g_obs[n_obs];
paper_controller g_ctrl;
std::uint8_t g_image[image_size<three_signal_encoder>()];

void fill_observations() {
  test::toy_world w(99);
  for (auto& o : g_obs) {
    o = w.observe();
    w.apply(test::toy_world::teacher(o));
  }
}

void BM_controller_learn_step(benchmark::State& st) {
  g_ctrl.reset();
  int i = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(g_ctrl.learn_step(g_obs[i]));
    i = (i + 1) & (n_obs - 1);
  }
  st.SetItemsProcessed(st.iterations());
}
BENCHMARK(BM_controller_learn_step);

void BM_controller_eval_step(benchmark::State& st) {
  int i = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(g_ctrl.eval_step(g_obs[i]));
    i = (i + 1) & (n_obs - 1);
  }
}
BENCHMARK(BM_controller_eval_step);

void BM_three_signal_encode(benchmark::State& st) {
  const three_signal_encoder enc;
  int i = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(enc.encode(g_obs[i]));
    i = (i + 1) & (n_obs - 1);
  }
}
BENCHMARK(BM_three_signal_encode);

void BM_fuzzy_classify(benchmark::State& st) {
  const fuzzy_encoder f;
  std::uint16_t mm = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(f.classify(mm, true));
    mm = static_cast<std::uint16_t>((mm + 37) % 6000);
  }
}
BENCHMARK(BM_fuzzy_classify);

void BM_policy_image_save_load(benchmark::State& st) {
  for (auto _ : st) {
    benchmark::DoNotOptimize(save_image(g_ctrl, 1, g_image, sizeof g_image));
    benchmark::DoNotOptimize(load_image(g_ctrl, g_image, sizeof g_image));
  }
  st.SetBytesProcessed(st.iterations() * static_cast<std::int64_t>(2 * sizeof g_image));
}
BENCHMARK(BM_policy_image_save_load);
}  // namespace

int main(int argc, char** argv) {
  fill_observations();
  std::printf("sizeof(paper_controller)        = %zu bytes (table %zu, budget %zu)\n", sizeof(paper_controller),
              sizeof(q16) * paper_controller::state_count * action_count,
              controller_ram_budget<three_signal_encoder>);
  std::printf("sizeof(seven_signal_controller) = %zu bytes\n", sizeof(seven_signal_controller));
  std::printf("policy image (paper)            = %zu bytes\n", image_size<three_signal_encoder>());
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
