// Fixed point against floating point on the host: the paper's R' controller
// step (encode + reward + update + ε-greedy) with rprime's fixed-point core
// and with the same algorithm in double and in float (bench/float_step.hpp),
// on the same 10,000 recorded observations of the golden toy scenario.
//
// Before timing, the three run the golden schedule (2000 teacher + 8000
// learning steps) on those observations and the program prints how often
// the float/double agents chose the fixed-point agent's action and the
// largest table difference, so the timed code is shown to compute the
// same thing. The fixed-point step is timed twice: with the full step
// record (core::paper_controller) and with telemetry::counters (the
// firmware's configuration; it must end with the same table).
//
// --transitions=<file>: also write the fixed-point run's transitions
// (step, state s', φ' as q16 raw, bump, action taken) as CSV for
// bench/tabular_numpy.py, and time core::agent replaying exactly them
// (BM_agent_replay, the learning core without the encoder).
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "core/scenario.hpp"
#include "float_step.hpp"
#include "rprime/core/controller.hpp"

using namespace rprime;

namespace {
constexpr int n_steps = test::golden_total_steps;
core::observation g_obs[n_steps];
core::action g_teacher[n_steps];

struct transition {
  core::encoded_state s;
  core::action a;
};
std::vector<transition> g_transitions;

core::paper_controller g_fixed;
core::controller<core::three_signal_encoder, core::telemetry::counters> g_fixed_counters;
bench::float_controller<double> g_double{test::golden_agent_seed};
bench::float_controller<float> g_float{test::golden_agent_seed};

// Records the golden scenario's observations (closed loop with the fixed
// controller) and the transitions the fixed controller saw.
void record() {
  test::run_golden_scenario(g_fixed, test::golden_config(), [](int i, const core::observation& o, core::action a) {
    g_obs[i] = o;
    g_teacher[i] = test::toy_world::teacher(o);
    const core::step_record& r = g_fixed.last();
    core::encoded_state s{};
    s.state = r.state;
    s.phi = r.phi;
    s.bump = r.bump;
    g_transitions.push_back({s, a});
  });
}

template <class C>
void run_schedule(C& c, core::action* acts) {
  for (int i = 0; i < n_steps; ++i) {
    acts[i] = i < test::golden_teach_steps ? c.teach_step(g_obs[i], g_teacher[i]) : c.learn_step(g_obs[i]);
  }
}

template <class T>
void report_agreement(const char* name, bench::float_controller<T>& c, const core::action* fixed_acts) {
  c.configure(test::golden_agent_seed);
  static core::action acts[n_steps];
  run_schedule(c, acts);
  int same = 0;
  for (int i = 0; i < n_steps; ++i) same += acts[i] == fixed_acts[i] ? 1 : 0;
  double worst = 0;
  for (int s = 0; s < 65; ++s) {
    for (int a = 0; a < 4; ++a) {
      const double d = std::fabs(g_fixed.value_double(static_cast<std::uint16_t>(s), static_cast<core::action>(a)) -
                                 static_cast<double>(c.value(s, a)));
      worst = d > worst ? d : worst;
    }
  }
  std::printf("agreement %-6s: same action on %d/%d steps, worst table difference %.3g, rho %.6g vs fixed %.6g\n", name,
              same, n_steps, worst, static_cast<double>(c.rho()), g_fixed.rho_double());
}

void check_agreement() {
  static core::action fixed_acts[n_steps];
  g_fixed.reset();
  (void)g_fixed.configure(test::golden_config());
  run_schedule(g_fixed, fixed_acts);
  std::printf("fixed table crc 0x%08X (golden 0x%08X on the closed loop)\n", g_fixed.table_crc(), test::golden_table_crc);
  static core::action counters_acts[n_steps];
  g_fixed_counters.reset();
  (void)g_fixed_counters.configure(test::golden_config());
  run_schedule(g_fixed_counters, counters_acts);
  int same = 0;
  for (int i = 0; i < n_steps; ++i) same += counters_acts[i] == fixed_acts[i] ? 1 : 0;
  std::printf("agreement counters: same action on %d/%d steps, table crc 0x%08X, rho %s\n", same, n_steps,
              g_fixed_counters.table_crc(), g_fixed_counters.rho_raw() == g_fixed.rho_raw() ? "identical" : "DIFFERS");
  report_agreement("double", g_double, fixed_acts);
  report_agreement("float", g_float, fixed_acts);
}

template <class C>
void learn_loop(benchmark::State& st, C& c) {
  int i = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(c.learn_step(g_obs[i]));
    if (++i == n_steps) i = 0;
  }
  st.SetItemsProcessed(st.iterations());
}

void BM_step_fixed(benchmark::State& st) {
  g_fixed.reset();
  (void)g_fixed.configure(test::golden_config());
  learn_loop(st, g_fixed);
}
BENCHMARK(BM_step_fixed);

void BM_step_fixed_counters(benchmark::State& st) {
  g_fixed_counters.reset();
  (void)g_fixed_counters.configure(test::golden_config());
  learn_loop(st, g_fixed_counters);
}
BENCHMARK(BM_step_fixed_counters);

void BM_step_double(benchmark::State& st) {
  g_double.configure(test::golden_agent_seed);
  learn_loop(st, g_double);
}
BENCHMARK(BM_step_double);

void BM_step_float(benchmark::State& st) {
  g_float.configure(test::golden_agent_seed);
  learn_loop(st, g_float);
}
BENCHMARK(BM_step_float);

// The learning core alone replaying the recorded transitions (teach mode:
// the recorded action is taken, so the table evolves exactly as recorded).
void BM_agent_replay(benchmark::State& st) {
  g_fixed.reset();
  (void)g_fixed.configure(test::golden_config());
  std::size_t i = 0;
  for (auto _ : st) {
    const transition& t = g_transitions[i];
    benchmark::DoNotOptimize(g_fixed.teach(t.s, t.a));
    if (++i == g_transitions.size()) {
      i = 0;
      g_fixed.reset_episode();
    }
  }
  st.SetItemsProcessed(st.iterations());
}
BENCHMARK(BM_agent_replay);

// --profile-steps=N: N learn steps of each variant, one noinline function
// each, so that callgrind's inclusive count of run_<variant> / N is the
// instructions per step (bench/run --profile).
template <class C>
[[gnu::noinline]] unsigned run_steps(C& c, long n) {
  unsigned sum = 0;
  for (long k = 0; k < n; ++k) sum += static_cast<unsigned>(c.learn_step(g_obs[k % n_steps]));
  return sum;
}
[[gnu::noinline]] unsigned run_fixed(long n) { return run_steps(g_fixed, n); }
[[gnu::noinline]] unsigned run_fixed_counters(long n) { return run_steps(g_fixed_counters, n); }
[[gnu::noinline]] unsigned run_double(long n) { return run_steps(g_double, n); }
[[gnu::noinline]] unsigned run_float(long n) { return run_steps(g_float, n); }

bool write_transitions(const char* path) {
  std::FILE* f = std::fopen(path, "w");
  if (f == nullptr) return false;
  std::fprintf(f, "step,state,phi_raw,bump,action\n");
  for (std::size_t i = 0; i < g_transitions.size(); ++i) {
    const transition& t = g_transitions[i];
    std::fprintf(f, "%zu,%u,%d,%d,%u\n", i, static_cast<unsigned>(t.s.state), static_cast<int>(t.s.phi.raw),
                 t.s.bump ? 1 : 0, static_cast<unsigned>(t.a));
  }
  return std::fclose(f) == 0;
}

// The table after one replay, for bench/tabular_numpy.py to compare with.
bool write_replayed_table(const char* path) {
  std::FILE* f = std::fopen(path, "w");
  if (f == nullptr) return false;
  std::fprintf(f, "state,action,value\n");
  for (int s = 0; s < 65; ++s) {
    for (int a = 0; a < 4; ++a) {
      std::fprintf(f, "%d,%d,%.9g\n", s, a, g_fixed.value_double(static_cast<std::uint16_t>(s), static_cast<core::action>(a)));
    }
  }
  std::fprintf(f, "rho,,%.12g\n", g_fixed.rho_double());
  return std::fclose(f) == 0;
}
}  // namespace

int main(int argc, char** argv) {
  const char* transitions_path = nullptr;
  long profile_steps = 0;
  int out = 1;
  for (int i = 1; i < argc; ++i) {
    if (std::strncmp(argv[i], "--transitions=", 14) == 0) {
      transitions_path = argv[i] + 14;
    } else if (std::strncmp(argv[i], "--profile-steps=", 16) == 0) {
      profile_steps = std::strtol(argv[i] + 16, nullptr, 10);
      if (profile_steps < 1) {
        std::fprintf(stderr, "fixed_vs_float_bench: --profile-steps needs a positive count\n");
        return 2;
      }
    } else {
      argv[out++] = argv[i];
    }
  }
  argc = out;
  record();
  check_agreement();
  if (profile_steps > 0) {
    g_fixed.reset();
    (void)g_fixed.configure(test::golden_config());
    g_fixed_counters.reset();
    (void)g_fixed_counters.configure(test::golden_config());
    g_double.configure(test::golden_agent_seed);
    g_float.configure(test::golden_agent_seed);
    const unsigned r = run_fixed(profile_steps) + run_fixed_counters(profile_steps) + run_double(profile_steps) +
                       run_float(profile_steps);
    std::printf("profile: %ld steps per variant (checksum %u)\n", profile_steps, r);
    return 0;
  }
  if (transitions_path != nullptr) {
    if (!write_transitions(transitions_path)) {
      std::fprintf(stderr, "fixed_vs_float_bench: cannot write %s\n", transitions_path);
      return 1;
    }
    // Replay once and print the result the Python replay must reproduce.
    g_fixed.reset();
    (void)g_fixed.configure(test::golden_config());
    for (const transition& t : g_transitions) (void)g_fixed.teach(t.s, t.a);
    std::printf("replay: %zu transitions, rho %.9g, table crc 0x%08X\n", g_transitions.size(), g_fixed.rho_double(),
                g_fixed.table_crc());
    const std::string table_path = std::string(transitions_path) + ".table.csv";
    if (!write_replayed_table(table_path.c_str())) {
      std::fprintf(stderr, "fixed_vs_float_bench: cannot write %s\n", table_path.c_str());
      return 1;
    }
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
