// Fuzzy encoding against fuzzylite (Debian libfuzzylite-dev, 6.0): 7 sonar
// readings -> (state, φ) for the paper's three-signal encoder, three ways,
// on the same 4096 random observations (every disc valid, 0..6000 mm):
//   BM_encode_rprime            core::three_signal_table_encoder::encode
//                               (state, φ, and each signal's set and
//                               degree): the host controller's encoder
//   BM_encode_rprime_computing  core::three_signal_encoder::encode, the
//                               table-free encoder of the Cortex-M builds
//   BM_encode_fl_highest        min of discs 1..5, then
//                               InputVariable::highestMembership on left,
//                               front and right (fuzzylite's cheapest path)
//   BM_encode_fl_terms          the same with a hand loop of per-term
//                               Term::membership calls
//   BM_encode_fl_engine         a full fl::Engine::process(): 3 inputs x 4
//                               trapezoids, 12 rules "if X is t then X_set
//                               is t", Maximum aggregation, Minimum
//                               implication, SmallestOfMaximum; the winner
//                               and its degree are the output's highest
//                               activated term
//   BM_state_rprime             7 readings -> state + φ only (the issue's
//                               "encoding into state + φ"; what the
//                               controller step uses):
//                               three_signal_table_encoder::encode_state
//   BM_state_rprime_computing   three_signal_encoder::encode_state
//   BM_state_fl_highest         the same two paths, returning state + φ
//   BM_state_fl_terms           only (same computation; the compiler may
//                               drop the per-signal stores on both sides)
// All use the same four trapezoids (the default band_config: a set falls
// 1 -> 0 across boundary ± half-width). Before timing, main() checks on
// every observation that the three fuzzylite paths give the same classes
// and degrees within 1/1024 as rprime's table encoder, that the table and
// the computing encoder agree bit for bit, and prints the worst difference;
// it exits 1 on disagreement. --profile-encodes=N: see encode_loop below.
#include <benchmark/benchmark.h>
#include <fl/Headers.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>

#include "rprime/core/agent.hpp"
#include "rprime/core/state_encoder.hpp"
#include "rprime/core/table_encoder.hpp"

using namespace rprime;

namespace {
constexpr int n_obs = 4096;  // a power of two
core::observation g_obs[n_obs];

const char* const term_names[4] = {"nearest", "near", "far", "farthest"};
const char* const input_names[3] = {"left", "front", "right"};

struct fl_model {
  fl::Engine engine;
  fl::InputVariable* in[3]{};
  fl::OutputVariable* out[3]{};
  const fl::Term* terms[3][4]{};
};

void build_model(fl_model& m) {
  const core::band_config b{};
  for (int v = 0; v < 3; ++v) {
    auto* in = new fl::InputVariable(input_names[v], -fl::inf, fl::inf);
    in->setRange(0, 6000);
    for (int t = 0; t < 4; ++t) {
      const double lo_fall = t < 3 ? b.boundary_mm[t] - b.half_width_mm[t] : fl::inf;
      const double hi_fall = t < 3 ? b.boundary_mm[t] + b.half_width_mm[t] : fl::inf;
      const double lo_rise = t > 0 ? b.boundary_mm[t - 1] - b.half_width_mm[t - 1] : -fl::inf;
      const double hi_rise = t > 0 ? b.boundary_mm[t - 1] + b.half_width_mm[t - 1] : -fl::inf;
      in->addTerm(new fl::Trapezoid(term_names[t], lo_rise, hi_rise, lo_fall, hi_fall));
      m.terms[v][t] = in->getTerm(static_cast<std::size_t>(t));
    }
    m.engine.addInputVariable(in);
    m.in[v] = in;

    auto* out = new fl::OutputVariable(std::string(input_names[v]) + "_set", -0.5, 3.5);
    out->setDefuzzifier(new fl::SmallestOfMaximum(100));
    out->setAggregation(new fl::Maximum);
    out->setDefaultValue(fl::nan);
    for (int t = 0; t < 4; ++t) out->addTerm(new fl::Triangle(term_names[t], t - 0.5, t, t + 0.5));
    m.engine.addOutputVariable(out);
    m.out[v] = out;
  }
  auto* rules = new fl::RuleBlock("classes");
  rules->setConjunction(new fl::Minimum);
  rules->setDisjunction(new fl::Maximum);
  rules->setImplication(new fl::Minimum);
  rules->setActivation(new fl::General);
  for (int v = 0; v < 3; ++v) {
    for (int t = 0; t < 4; ++t) {
      rules->addRule(fl::Rule::parse(std::string("if ") + input_names[v] + " is " + term_names[t] + " then " +
                                         input_names[v] + "_set is " + term_names[t],
                                     &m.engine));
    }
  }
  m.engine.addRuleBlock(rules);
  std::string why;
  if (!m.engine.isReady(&why)) {
    std::fprintf(stderr, "fuzzy_vs_fuzzylite_bench: fuzzylite engine not ready: %s\n", why.c_str());
    std::exit(1);
  }
}

struct fl_encoded {
  int state = 0;
  double phi = 0;
  int set[3]{};
  double degree[3]{};
};

int index_of_term(const fl::Term* t, const fl_model& m, int v) {
  for (int i = 0; i < 4; ++i) {
    if (t == m.terms[v][i] || t->getName() == m.terms[v][i]->getName()) return i;
  }
  return -1;
}

double front_min(const core::observation& o) {
  std::uint16_t f = o.range_mm[1];
  for (int d = 2; d <= 5; ++d) f = o.range_mm[d] < f ? o.range_mm[d] : f;
  return f;
}

fl_encoded finish(fl_encoded e) {
  e.phi = (e.degree[0] + e.degree[1] + e.degree[2]) / 3.0;
  e.state = (e.set[0] << 4) | (e.set[1] << 2) | e.set[2];
  return e;
}

fl_encoded encode_highest(const fl_model& m, const core::observation& o) {
  const double x[3] = {static_cast<double>(o.range_mm[0]), front_min(o), static_cast<double>(o.range_mm[6])};
  fl_encoded e;
  for (int v = 0; v < 3; ++v) {
    fl::scalar y = 0;
    const fl::Term* t = m.in[v]->highestMembership(x[v], &y);
    e.set[v] = index_of_term(t, m, v);
    e.degree[v] = y;
  }
  return finish(e);
}

fl_encoded encode_terms(const fl_model& m, const core::observation& o) {
  const double x[3] = {static_cast<double>(o.range_mm[0]), front_min(o), static_cast<double>(o.range_mm[6])};
  fl_encoded e;
  for (int v = 0; v < 3; ++v) {
    double best = -1;
    for (int t = 0; t < 4; ++t) {
      const double y = m.terms[v][t]->membership(x[v]);
      if (y > best) {
        best = y;
        e.set[v] = t;
      }
    }
    e.degree[v] = best;
  }
  return finish(e);
}

fl_encoded encode_engine(fl_model& m, const core::observation& o) {
  m.in[0]->setValue(o.range_mm[0]);
  m.in[1]->setValue(front_min(o));
  m.in[2]->setValue(o.range_mm[6]);
  m.engine.process();
  fl_encoded e;
  for (int v = 0; v < 3; ++v) {
    const fl::Activated* a = m.out[v]->fuzzyOutput()->highestActivatedTerm();
    e.set[v] = a == nullptr ? -1 : static_cast<int>(std::lround(m.out[v]->getValue()));
    e.degree[v] = a == nullptr ? 0 : a->getDegree();
  }
  return finish(e);
}

// The state and φ of an encoding (the BM_state_* outputs).
struct fl_state {
  int state = 0;
  double phi = 0;
};
fl_state state_of(const fl_encoded& e) { return {e.state, e.phi}; }

fl_model g_model;
const core::three_signal_table_encoder g_enc;  // the host's
const core::three_signal_encoder g_computing;  // the Cortex-M builds'

bool same(const core::encoded_state& a, const core::encoded_state& b) {
  for (int v = 0; v < 3; ++v) {
    if (a.set[v] != b.set[v] || a.degree[v] != b.degree[v]) return false;
  }
  return a.state == b.state && a.phi == b.phi && a.bump == b.bump && a.signal_count == b.signal_count;
}

// Worst |degree difference| over every observation and signal, or -1 when
// a class or the state differs.
template <class Encode>
double worst_difference(const char* name, Encode&& encode) {
  double worst = 0;
  for (const core::observation& o : g_obs) {
    const core::encoded_state r = g_enc.encode(o);
    const core::state_phi lean = g_enc.encode_state(o);
    if (lean.state != r.state || lean.phi != r.phi) return -1;
    const core::state_phi lean_c = g_computing.encode_state(o);
    if (!same(r, g_computing.encode(o)) || lean_c.state != lean.state || lean_c.phi != lean.phi) {
      std::fprintf(stderr, "%s: the table and the computing encoder differ\n", name);
      return -1;
    }
    const fl_encoded f = encode(o);
    for (int v = 0; v < 3; ++v) {
      if (f.set[v] != static_cast<int>(r.set[v])) {
        std::fprintf(stderr, "%s: class differs (signal %d: %d vs rprime %d)\n", name, v, f.set[v],
                     static_cast<int>(r.set[v]));
        return -1;
      }
      worst = std::fmax(worst, std::fabs(f.degree[v] - r.degree[v].to_double()));
    }
    if (f.state != r.state) return -1;
    worst = std::fmax(worst, std::fabs(f.phi - r.phi.to_double()));
  }
  return worst;
}

void fill_observations() {
  core::rng_stream rng(7, 3);
  for (core::observation& o : g_obs) {
    for (auto& mm : o.range_mm) mm = static_cast<std::uint16_t>(rng.next() % 6001u);
    o.valid_mask = 0x7F;
    o.bump = false;
  }
}

void BM_encode_rprime(benchmark::State& st) {
  int i = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(g_enc.encode(g_obs[i]));
    i = (i + 1) & (n_obs - 1);
  }
  st.SetItemsProcessed(st.iterations());
}
BENCHMARK(BM_encode_rprime);

void BM_encode_rprime_computing(benchmark::State& st) {
  int i = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(g_computing.encode(g_obs[i]));
    i = (i + 1) & (n_obs - 1);
  }
  st.SetItemsProcessed(st.iterations());
}
BENCHMARK(BM_encode_rprime_computing);

void BM_encode_fl_highest(benchmark::State& st) {
  int i = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(encode_highest(g_model, g_obs[i]));
    i = (i + 1) & (n_obs - 1);
  }
  st.SetItemsProcessed(st.iterations());
}
BENCHMARK(BM_encode_fl_highest);

void BM_encode_fl_terms(benchmark::State& st) {
  int i = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(encode_terms(g_model, g_obs[i]));
    i = (i + 1) & (n_obs - 1);
  }
  st.SetItemsProcessed(st.iterations());
}
BENCHMARK(BM_encode_fl_terms);

void BM_state_rprime(benchmark::State& st) {
  int i = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(g_enc.encode_state(g_obs[i]));
    i = (i + 1) & (n_obs - 1);
  }
  st.SetItemsProcessed(st.iterations());
}
BENCHMARK(BM_state_rprime);

void BM_state_rprime_computing(benchmark::State& st) {
  int i = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(g_computing.encode_state(g_obs[i]));
    i = (i + 1) & (n_obs - 1);
  }
  st.SetItemsProcessed(st.iterations());
}
BENCHMARK(BM_state_rprime_computing);

void BM_state_fl_highest(benchmark::State& st) {
  int i = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(state_of(encode_highest(g_model, g_obs[i])));
    i = (i + 1) & (n_obs - 1);
  }
  st.SetItemsProcessed(st.iterations());
}
BENCHMARK(BM_state_fl_highest);

void BM_state_fl_terms(benchmark::State& st) {
  int i = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(state_of(encode_terms(g_model, g_obs[i])));
    i = (i + 1) & (n_obs - 1);
  }
  st.SetItemsProcessed(st.iterations());
}
BENCHMARK(BM_state_fl_terms);

void BM_encode_fl_engine(benchmark::State& st) {
  int i = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(encode_engine(g_model, g_obs[i]));
    i = (i + 1) & (n_obs - 1);
  }
  st.SetItemsProcessed(st.iterations());
}
BENCHMARK(BM_encode_fl_engine);

// --profile-encodes=N: N encodes of the bench's observations per rprime
// path, in one noinline loop per path (the BM_ loop, the result kept in
// memory as DoNotOptimize does), so that callgrind's count of
// encode_loop<profile_<path>...> / N is the instructions per encode, loop
// included; profile_loop is the loop alone (command in
// docs/PERFORMANCE.md, "How each figure is obtained").
template <class Encode>
[[gnu::noinline]] unsigned encode_loop(Encode&& encode, long n) {
  unsigned sum = 0;
  int i = 0;
  for (long k = 0; k < n; ++k) {
    const auto e = encode(g_obs[i]);
    benchmark::DoNotOptimize(e);
    sum += e.state;
    i = (i + 1) & (n_obs - 1);
  }
  return sum;
}
[[gnu::noinline]] unsigned profile_state_table(long n) {
  return encode_loop([](const core::observation& o) { return g_enc.encode_state(o); }, n);
}
[[gnu::noinline]] unsigned profile_state_computing(long n) {
  return encode_loop([](const core::observation& o) { return g_computing.encode_state(o); }, n);
}
[[gnu::noinline]] unsigned profile_encode_table(long n) {
  return encode_loop([](const core::observation& o) { return g_enc.encode(o); }, n);
}
[[gnu::noinline]] unsigned profile_encode_computing(long n) {
  return encode_loop([](const core::observation& o) { return g_computing.encode(o); }, n);
}
[[gnu::noinline]] unsigned profile_loop(long n) {
  return encode_loop([](const core::observation& o) { return core::state_phi{o.range_mm[0], core::q16::one(), o.bump}; }, n);
}
}  // namespace

int main(int argc, char** argv) {
  long profile_encodes = 0;
  int out = 1;
  for (int i = 1; i < argc; ++i) {
    if (std::strncmp(argv[i], "--profile-encodes=", 18) == 0) {
      profile_encodes = std::strtol(argv[i] + 18, nullptr, 10);
      if (profile_encodes < 1) {
        std::fprintf(stderr, "fuzzy_vs_fuzzylite_bench: --profile-encodes needs a positive count\n");
        return 2;
      }
    } else {
      argv[out++] = argv[i];
    }
  }
  argc = out;
  fill_observations();
  build_model(g_model);
  const double d_highest = worst_difference("highestMembership", [](const core::observation& o) { return encode_highest(g_model, o); });
  const double d_terms = worst_difference("membership", [](const core::observation& o) { return encode_terms(g_model, o); });
  const double d_engine = worst_difference("Engine::process", [](const core::observation& o) { return encode_engine(g_model, o); });
  std::printf("agreement over %d observations (classes and state equal; worst degree/phi difference, limit %.6f):\n"
              "  highestMembership %.3g, per-term membership %.3g, Engine::process %.3g\n",
              n_obs, 1.0 / 1024, d_highest, d_terms, d_engine);
  const double limit = 1.0 / 1024;
  if (d_highest < 0 || d_terms < 0 || d_engine < 0 || d_highest > limit || d_terms > limit || d_engine > limit) {
    std::fprintf(stderr, "fuzzy_vs_fuzzylite_bench: the encoders disagree\n");
    return 1;
  }
  if (profile_encodes > 0) {
    const unsigned r = profile_state_table(profile_encodes) + profile_state_computing(profile_encodes) +
                       profile_encode_table(profile_encodes) + profile_encode_computing(profile_encodes) +
                       profile_loop(profile_encodes);
    std::printf("profile: %ld encodes per path (checksum %u)\n", profile_encodes, r);
    return 0;
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
