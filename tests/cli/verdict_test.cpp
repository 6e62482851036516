// The variants' win rule (experiment.hpp: win_rule, judge) and the
// windows.csv writer, on hand-made runs.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <sstream>

#include "rprime/experiment/experiment.hpp"

using namespace rprime;
using namespace rprime::experiment;

namespace {

// 12 seeds; per arm: collision steps for seed k, distance (m) and forward steps of 1000.
struct arm_data {
  const char* name;
  double (*collisions)(int k);
  double distance_m;
  std::uint64_t forward;
};

void build(const std::vector<arm_data>& arms, experiment_spec& spec, experiment_result& res) {
  spec = experiment_spec{};
  spec.seeds = 12;
  condition c;
  c.world = "holdout";
  spec.conditions = {c};
  for (const auto& a : arms) {
    arm_def d;
    REQUIRE(parse_arm(a.name, d).ok());
    spec.arms.push_back(d);
  }
  res = experiment_result{};
  for (std::size_t ai = 0; ai < arms.size(); ++ai) {
    for (int k = 1; k <= 12; ++k) {
      res.keys.push_back({0, core::algorithm::r, static_cast<std::uint64_t>(k), ai});
      run_outcome o;
      o.ok = true;
      o.learn.steps = 1000;
      o.learn.forward = arms[ai].forward;
      o.learn.distance_mm = arms[ai].distance_m * 1000.0;
      o.learn.collisions = static_cast<std::uint64_t>(arms[ai].collisions(k));
      res.outcomes.push_back(o);
    }
  }
}

}  // namespace

TEST_CASE("the win rule: Holm across candidates against the better of r and q, no win from moving less") {
  experiment_spec spec;
  experiment_result res;
  build({{"r", [](int) { return 100.0; }, 10.0, 300},
         {"q", [](int) { return 50.0; }, 10.0, 300},
         {"rprime-acted", [](int k) { return 30.0 + k; }, 10.0, 300},  // wins: every seed below q, distinct |d|
         {"rprime", [](int k) { return 20.0 + k; }, 9.0, 300},          // lower per metre, but 10% less distance
         {"qprime", [](int k) { return 30.0 + k; }, 10.0, 280},         // significant, but forward 6.7% below q
         {"q+reflex", [](int) { return 1.0; }, 10.0, 300}},             // reported, never a candidate
        spec, res);
  const win_verdict v = judge(spec, res, 0);
  REQUIRE(v.applicable);
  CHECK(v.baseline == "q");
  REQUIRE(v.candidates.size() == 3);
  const win_candidate& a = v.candidates[0];
  CHECK(a.arm == "rprime-acted");
  CHECK(a.baseline_mean == Approx(5.0));
  CHECK(a.p == Approx(2.0 / 4096.0));        // exact Wilcoxon, all 12 differences negative
  CHECK(a.p_holm == Approx(3.0 * 2.0 / 4096.0));  // tied with rprime at the smallest p: 3x, then max(3x, 2x)
  CHECK(a.win);
  CHECK(a.reason.empty());
  CHECK_FALSE(v.candidates[1].win);
  CHECK(v.candidates[1].distance_ratio == Approx(0.9));
  CHECK(v.candidates[1].reason.find("distance") != std::string::npos);
  CHECK_FALSE(v.candidates[2].win);
  CHECK(v.candidates[2].forward_ratio == Approx(280.0 / 300.0));
  CHECK(v.candidates[2].reason.find("forward") != std::string::npos);

  const auto j = nlohmann::json::parse(summary_json(spec, res));
  CHECK(j["schema"] == "rprime-experiment/3");
  CHECK(j["decision"]["validation_world"] == "holdout");
  CHECK(j["decision"]["judged"] == true);
  REQUIRE(j["decision"]["winners"].size() == 1);
  CHECK(j["decision"]["winners"][0] == "rprime-acted");
  CHECK(j["conditions"][0]["verdict"]["baseline"] == "q");
}

TEST_CASE("the win rule needs p below alpha after correction and a lower mean") {
  experiment_spec spec;
  experiment_result res;
  // r is the baseline here (fewer collisions than q). A candidate above it never wins;
  // one below it on only 10 of 12 seeds fails alpha = 0.01.
  build({{"r", [](int) { return 50.0; }, 10.0, 300},
         {"q", [](int) { return 80.0; }, 10.0, 300},
         {"diffq", [](int k) { return 60.0 + k; }, 10.0, 300},
         {"rprime-acted", [](int k) { return k <= 10 ? 39.0 + k : 50.0 + k; }, 10.0, 300}},
        spec, res);
  const win_verdict v = judge(spec, res, 0);
  REQUIRE(v.applicable);
  CHECK(v.baseline == "r");
  REQUIRE(v.candidates.size() == 2);
  CHECK_FALSE(v.candidates[0].win);
  CHECK(v.candidates[0].reason.find("not lower") != std::string::npos);
  CHECK_FALSE(v.candidates[1].win);
  CHECK(v.candidates[1].p_holm >= 0.01);
  CHECK(v.candidates[1].reason.find("Holm") != std::string::npos);
  const auto j = nlohmann::json::parse(summary_json(spec, res));
  CHECK(j["decision"]["winners"].empty());
  // Not the validation world: no decision.
  spec.win.validation_world = "elsewhere";
  CHECK(nlohmann::json::parse(summary_json(spec, res))["decision"]["judged"] == false);
}

TEST_CASE("the win rule's roles come from the variants, not from the arms' names") {
  auto arm = [](const char* name) {
    arm_def d;
    REQUIRE(parse_arm(name, d).ok());
    return d;
  };
  CHECK(arm("r").is_baseline());
  CHECK(arm("q").is_baseline());
  CHECK_FALSE(arm("r").is_candidate());
  CHECK_FALSE(arm("r+reflex").is_baseline());   // the reflex: reported, never judged
  CHECK_FALSE(arm("r+reflex").is_candidate());
  CHECK(arm("teacher").is_reference());
  CHECK_FALSE(arm("teacher").is_candidate());
  CHECK_FALSE(arm("teacher").is_baseline());
  CHECK(arm("q-interp").is_candidate());
  CHECK(arm("rprime").is_candidate());
  CHECK_FALSE(arm("q-interp+reflex").is_candidate());
  // Every variant has exactly one role, and only the published R and Q are baselines.
  for (const variant_def& v : variants()) {
    const arm_def a = arm(v.name);
    INFO(v.name);
    CHECK(int{a.is_baseline()} + int{a.is_candidate()} + int{a.is_reference()} == 1);
    CHECK(a.is_baseline() == (std::string(v.name) == "r" || std::string(v.name) == "q"));
  }
}

TEST_CASE("windows.csv of one run outside a sweep is the sweep's windows.csv of that run") {
  experiment_spec spec;
  experiment_result res;
  build({{"qprime", [](int k) { return double(k); }, 10.0, 500}}, spec, res);
  spec.seeds = 1;
  res.keys.resize(1);
  res.outcomes.resize(1);
  res.keys[0].seed = 7;
  window_row w1;
  w1.ph = phase::teacher;
  w1.step_begin = 0;
  w1.step_end = 500;
  w1.collisions = 3;
  w1.forward = 400;
  w1.distance_mm = 1234.5;
  window_row w2 = w1;
  w2.ph = phase::learn;
  w2.step_begin = 500;
  w2.step_end = 1000;
  w2.rho = 1.25;
  w2.mean_phi = 0.5;
  res.outcomes[0].windows = {w1, w2};
  std::ostringstream sweep;
  write_windows_csv(sweep, spec, res);
  std::ostringstream alone;
  csv_writer w(alone);
  write_windows_header(w);
  write_windows_rows(w, spec.conditions[0].label(), "qprime", 7, res.outcomes[0].windows);
  CHECK(w.rows() == 3);
  CHECK(alone.str() == sweep.str());
}
