// The scripted teacher as the evaluation's reference arm: it starts from the
// same poses as a learned table, trips none of the stuck rules in the
// shipped worlds, and `rprime experiment --variant teacher` reports every
// arm's greedy figures as ratios to it.
#include <catch2/catch.hpp>

#include <cmath>
#include <memory>

#include <nlohmann/json.hpp>

#include "cli_test_support.hpp"
#include "rprime/experiment/experiment.hpp"
#include "rprime/experiment/runner.hpp"
#include "rprime/sim/loader.hpp"

using namespace rprime::experiment;

namespace {

std::unique_ptr<runtime_controller> paper_controller() {
  auto c = std::make_unique<runtime_controller>(encoder_kind::three);
  REQUIRE(c->configure(rprime::core::agent_config{}) == rprime::core::status::ok);
  return c;
}

}  // namespace

TEST_CASE("the teacher and a table are evaluated from the same start poses") {
  const auto w = rprime::sim::open_world("corridor");
  REQUIRE(w.ok());
  std::vector<eval_point> by_table;
  std::vector<eval_point> by_teacher;
  eval_summary a;
  eval_summary b;
  eval_options o;
  o.episodes = 4;
  o.steps = 50;
  o.trajectory = &by_table;
  auto c1 = paper_controller();
  REQUIRE(evaluate_greedy(w.value(), rprime::sim::robot_config{}, *c1, 99, o, a).ok());
  o.trajectory = &by_teacher;
  o.teacher_drives = true;
  auto c2 = paper_controller();
  REQUIRE(evaluate_greedy(w.value(), rprime::sim::robot_config{}, *c2, 99, o, b).ok());
  REQUIRE(by_table.size() == 200);
  REQUIRE(by_teacher.size() == 200);
  for (std::size_t ep = 0; ep < 4; ++ep) {
    // After one step both are within one step's travel (25 mm) of the same pose.
    const eval_point& p = by_table[ep * 50];
    const eval_point& q = by_teacher[ep * 50];
    CHECK(p.episode == ep);
    CHECK(std::hypot(p.x_mm - q.x_mm, p.y_mm - q.y_mm) <= 40.0);  // forward 25 mm, backward 15 mm
    if (ep > 0) {  // and the poses differ between episodes
      const eval_point& prev = by_table[(ep - 1) * 50];
      CHECK(std::hypot(p.x_mm - prev.x_mm, p.y_mm - prev.y_mm) > 100.0);
    }
  }
  CHECK(b.forward > a.forward / 2);  // the teacher drove (the untrained table's ties pick forward too)
}

TEST_CASE("the scripted teacher is never pinned or stuck in the shipped worlds", "[teacher]") {
  for (const char* name : {"corridor", "cluttered", "people", "validation", "holdout", "lab"}) {
    const auto w = rprime::sim::open_world(name);
    REQUIRE(w.ok());
    eval_options o;
    o.episodes = 10;
    o.steps = 2000;
    o.teacher_drives = true;
    eval_summary s;
    auto c = paper_controller();
    REQUIRE(evaluate_greedy(w.value(), rprime::sim::robot_config{}, *c, eval_seed(1), o, s).ok());
    INFO(name << ": " << s.collisions << " collision steps, " << s.distance_mm / 1000.0 << " m, coverage "
              << s.coverage_per_episode() << ", dither " << s.dither);
    CHECK(s.steps == 20000);
    CHECK(s.pinned == 0);
    CHECK(s.stuck == 0);
    CHECK(s.longest_collision_run < 50);
    CHECK(s.dither == 0);
    CHECK(s.collisions_per_1000() <= 1.0);
    CHECK(s.metres_per_1000() >= 10.0);
  }
}

TEST_CASE("experiment --variant teacher reports every arm's greedy figures as ratios to the teacher") {
  cli_test::temp_dir d;
  const auto r = cli_test::run_rprime({"experiment", "--variant", "teacher,q,rprime", "--seeds", "2", "--teacher-steps",
                                       "200", "--steps", "600", "--eval-episodes", "2", "--eval-steps", "300",
                                       "--no-plot", "--out", d.path});
  INFO(r.out << r.err);
  REQUIRE(r.code == 0);
  CHECK(r.out.find("greedy evaluation (x teacher") != std::string::npos);
  const auto s = nlohmann::json::parse(cli_test::slurp(d / "summary.json"));
  CHECK(s["schema"] == "rprime-experiment/3");
  CHECK(s["eval_full_length"] == true);
  const auto& c = s["conditions"][0];
  CHECK(c["greedy"]["reference"] == "teacher");
  const auto& g = c["greedy"]["arms"];
  for (const char* key : {"collisions_per_1000", "metres_per_1000", "coverage_cells", "pinned_episodes",
                          "dither_fraction", "parked_episodes"}) {
    INFO(key);
    CHECK(g["q"].contains(key));
    CHECK(g["teacher"][key].contains("to_teacher"));
  }
  const double tm = g["teacher"]["metres_per_1000"]["mean"];
  const double qm = g["q"]["metres_per_1000"]["mean"];
  REQUIRE(tm > 0.0);
  CHECK(g["teacher"]["metres_per_1000"]["to_teacher"] == 1.0);
  CHECK(g["q"]["metres_per_1000"]["to_teacher"].get<double>() == Approx(qm / tm));
  // The teacher is a reference, never a win-rule candidate.
  for (const auto& cand : c["verdict"]["candidates"]) CHECK(cand["arm"] != "teacher");
  // runs.csv has the first and the last 2000 learning steps' collisions.
  const std::string runs = cli_test::slurp(d / "runs.csv");
  CHECK(runs.find("learn_collisions_first2000") != std::string::npos);
  CHECK(runs.find("learn_collisions_last2000") != std::string::npos);
  CHECK(runs.find("eval_coverage_cells") != std::string::npos);
}

TEST_CASE("without a teacher arm the ratios are null, and the table says how to get them") {
  cli_test::temp_dir d;
  const auto r = cli_test::run_rprime({"experiment", "--variant", "q", "--seeds", "1", "--teacher-steps", "100",
                                       "--steps", "200", "--eval-episodes", "1", "--eval-steps", "100", "--no-plot",
                                       "--out", d.path});
  REQUIRE(r.code == 0);
  CHECK(r.out.find("add --variant teacher") != std::string::npos);
  const auto s = nlohmann::json::parse(cli_test::slurp(d / "summary.json"));
  CHECK(s["conditions"][0]["greedy"]["reference"].is_null());
  CHECK(s["conditions"][0]["greedy"]["arms"]["q"]["metres_per_1000"]["to_teacher"].is_null());
}

TEST_CASE("the goals: collisions, pinned, distance and coverage against the teacher, learning over seeds") {
  // Arm 0 the teacher, arm 1 a learner; 6 seeds each, values set by hand.
  experiment_result res;
  for (std::size_t arm = 0; arm < 2; ++arm) {
    for (std::uint64_t seed = 1; seed <= 6; ++seed) {
      res.keys.push_back({0, rprime::core::algorithm::rprime, seed, arm});
      run_outcome o;
      o.ok = true;
      o.eval.episodes = 10;
      o.eval.steps = 20000;
      o.eval.distance_mm = arm == 0 ? 400000.0 : 300000.0;  // 20 vs 15 m per 1000 steps: x0.75
      o.eval.coverage_cells = arm == 0 ? 500 : 280;       // 50 vs 28 cells per episode: x0.56
      o.eval.collisions = arm == 0 ? 0 : 30;              // 1.5 per 1000
      o.eval.pinned = 0;
      o.learn_head_collisions = 10;
      o.learn_tail_collisions = seed <= 5 ? 3 : 12;  // 5 of 6 seeds improve
      res.outcomes.push_back(o);
    }
  }
  const goal_check g = check_goals(res, 0, 1, 0, goal_rule{});
  CHECK(g.seeds == 6);
  CHECK(g.collisions_per_1000 == Approx(1.5));
  CHECK(g.collisions);
  CHECK(g.no_pinned);
  CHECK(g.has_reference);
  CHECK(g.distance_ratio == Approx(0.75));
  CHECK(g.distance);
  CHECK(g.coverage_ratio == Approx(0.56));
  CHECK_FALSE(g.coverage);  // below 60% of the teacher's
  CHECK(g.improved_seeds == 5);
  CHECK(g.learning);  // 5/6 = 25/30
  CHECK_FALSE(g.all);

  res.outcomes[10].learn_tail_collisions = 10;  // seed 5: not below its first 2000, no longer improved
  res.outcomes[9].eval.pinned = 1;
  const goal_check h = check_goals(res, 0, 1, 0, goal_rule{});
  CHECK(h.improved_seeds == 4);
  CHECK_FALSE(h.learning);
  CHECK(h.pinned_episodes == 1);
  CHECK_FALSE(h.no_pinned);

  const goal_check none = check_goals(res, 0, 1, static_cast<std::size_t>(-1), goal_rule{});
  CHECK_FALSE(none.has_reference);
  CHECK_FALSE(none.all);
}
