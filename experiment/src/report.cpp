// The experiment's outputs: runs.csv, windows.csv, summary.json and the
// printed table (experiment.hpp; formats: docs/EXPERIMENTS.md).
#include <cstdio>
#include <string>

#include <nlohmann/json.hpp>

#include "rprime/experiment/csv.hpp"
#include "rprime/experiment/experiment.hpp"
#include "rprime/experiment/stats.hpp"

namespace rprime::experiment {
namespace {

double u(std::uint64_t v) { return static_cast<double>(v); }

std::string fmt(double v, int prec) {
  char buf[64];
  (void)std::snprintf(buf, sizeof buf, "%.*f", prec, v);
  return buf;
}

std::string fmt_p(double p) {
  char buf[32];
  if (p < 0.001) {
    (void)std::snprintf(buf, sizeof buf, "%.1e", p);
  } else {
    (void)std::snprintf(buf, sizeof buf, "%.3f", p);
  }
  return buf;
}


double mean_of(const std::vector<double>& v) { return describe(v).mean; }

// The greedy figures of summary.json and the printed table, by run metric.
struct greedy_figure {
  const char* key;     // summary.json key
  const char* metric;  // run_metrics() name
  int prec;            // printed decimals
};
constexpr greedy_figure greedy_figures[] = {
    {"collisions_per_1000", "eval_collisions_per_1000", 2}, {"metres_per_1000", "eval_metres_per_1000", 2},
    {"coverage_cells", "eval_coverage_cells", 1},           {"pinned_episodes", "eval_pinned", 2},
    {"dither_fraction", "eval_dither_fraction", 3},         {"parked_episodes", "eval_parked", 2},
};


}  // namespace

void write_runs_csv(std::ostream& os, const experiment_spec& spec, const experiment_result& res) {
  const std::vector<arm_def> arms = arm_list(spec);
  csv_writer w(os);
  w.field("condition").field("world").field("phi").field("beta").field("band_scale").field("noise");
  w.field("arm").field("seed");
  for (const auto& m : run_metrics()) w.field(m.name);
  w.field("eval_episodes").field("eval_steps").field("saturations").field("table_crc");
  w.end_row();
  for (std::size_t i = 0; i < res.keys.size(); ++i) {
    const run_key& k = res.keys[i];
    const condition& c = spec.conditions[k.condition];
    const run_outcome& o = res.outcomes[i];
    w.field(c.label()).field(c.world).field(core::to_string(c.phi)).field(c.beta).field(c.band_scale).field(c.noise);
    w.field(arms[k.arm].name).field(k.seed);
    for (const auto& m : run_metrics()) w.field(m.get(o));
    char crc[16];
    (void)std::snprintf(crc, sizeof crc, "%08x", o.table_crc);
    w.field(o.eval.episodes).field(o.eval.steps).field(o.saturations).field(crc);
    w.end_row();
  }
}

void write_windows_header(csv_writer& w) {
  w.header({"condition", "arm", "seed", "phase", "step_begin", "step_end", "collisions", "contacts",
            "cumulative_collisions", "forward_fraction", "distance_m", "rho", "mean_phi"});
}

void write_windows_rows(csv_writer& w, const std::string& condition, const std::string& arm, std::uint64_t seed,
                        const std::vector<window_row>& rows) {
  for (const window_row& r : rows) {
    const auto n = r.step_end - r.step_begin;
    w.field(condition).field(arm).field(seed).field(to_string(r.ph)).field(r.step_begin);
    w.field(r.step_end).field(r.collisions).field(r.contacts).field(r.cumulative_collisions);
    w.field(n ? u(r.forward) / u(n) : 0.0).field(r.distance_mm / 1000.0).field(r.rho).field(r.mean_phi);
    w.end_row();
  }
}

void write_windows_csv(std::ostream& os, const experiment_spec& spec, const experiment_result& res) {
  const std::vector<arm_def> arms = arm_list(spec);
  csv_writer w(os);
  write_windows_header(w);
  for (std::size_t i = 0; i < res.keys.size(); ++i) {
    const run_key& k = res.keys[i];
    write_windows_rows(w, spec.conditions[k.condition].label(), arms[k.arm].name, k.seed, res.outcomes[i].windows);
  }
}

namespace {

nlohmann::ordered_json greedy_json(const experiment_result& res, std::size_t ci, const std::vector<arm_def>& arms) {
  nlohmann::ordered_json g;
  const std::size_t ref = reference_arm(arms);
  g["reference"] = ref < arms.size() ? nlohmann::ordered_json(arms[ref].name) : nlohmann::ordered_json(nullptr);
  nlohmann::ordered_json per = nlohmann::ordered_json::object();
  for (std::size_t a = 0; a < arms.size(); ++a) {
    nlohmann::ordered_json aj = nlohmann::ordered_json::object();
    for (const greedy_figure& f : greedy_figures) {
      const metric_def* m = find_metric(f.metric);
      const summary_stats s = describe(metric_values(res, ci, a, *m));
      nlohmann::ordered_json fj = {{"mean", s.mean}, {"sd", s.sd}, {"to_teacher", nullptr}};
      if (ref < arms.size()) {
        const double t = mean_of(metric_values(res, ci, ref, *m));
        if (t != 0.0) fj["to_teacher"] = s.mean / t;
      }
      aj[f.key] = fj;
    }
    if (a != ref) {
      const goal_check gc = check_goals(res, ci, a, ref < arms.size() ? ref : static_cast<std::size_t>(-1), goal_rule{});
      auto ratio_ok = [&](bool ok) { return gc.has_reference ? nlohmann::ordered_json(ok) : nlohmann::ordered_json(nullptr); };
      aj["goals"] = {{"collisions", gc.collisions},
                     {"no_pinned", gc.no_pinned},
                     {"pinned_episodes", gc.pinned_episodes},
                     {"distance", ratio_ok(gc.distance)},
                     {"coverage", ratio_ok(gc.coverage)},
                     {"learning", gc.learning},
                     {"improved_seeds", gc.improved_seeds},
                     {"seeds", gc.seeds},
                     {"all", gc.all}};
    }
    per[arms[a].name] = aj;
  }
  g["arms"] = per;
  return g;
}

}  // namespace

std::string summary_json(const experiment_spec& spec, const experiment_result& res) {
  nlohmann::ordered_json j;
  const std::vector<arm_def> arms = arm_list(spec);
  j["schema"] = "rprime-experiment/3";
  j["seeds"] = spec.seeds;
  j["first_seed"] = spec.first_seed;
  j["teacher_steps"] = spec.base.teacher_steps;
  j["learn_steps"] = spec.base.learn_steps;
  j["eval_episodes"] = spec.base.eval_episodes;
  j["eval_steps"] = spec.base.eval_steps;
  j["eval_full_length"] = spec.base.eval_full_length;
  j["alpha"] = spec.base.agent.alpha.to_double();
  j["epsilon"] = spec.base.agent.epsilon.to_double();
  j["gamma"] = spec.base.agent.q.gamma.to_double();
  j["win_rule"] = {{"metric", spec.win.metric},
                   {"alpha", spec.win.alpha},
                   {"tolerance", spec.win.tolerance},
                   {"validation_world", spec.win.validation_world}};
  {
    const goal_rule gr{};
    j["goal_rule"] = {{"max_collisions_per_1000", gr.max_collisions_per_1000},
                      {"max_pinned_episodes", 0},
                      {"min_distance_to_teacher", gr.min_distance_to_teacher},
                      {"min_coverage_to_teacher", gr.min_coverage_to_teacher},
                      {"min_improved_share", gr.min_improved_share}};
  }
  nlohmann::ordered_json metrics = nlohmann::ordered_json::object();
  for (const auto& m : run_metrics()) metrics[m.name] = m.description;
  j["metrics"] = metrics;
  nlohmann::ordered_json conds = nlohmann::ordered_json::array();
  for (std::size_t ci = 0; ci < spec.conditions.size(); ++ci) {
    const condition& c = spec.conditions[ci];
    nlohmann::ordered_json cj;
    cj["label"] = c.label();
    cj["world"] = c.world;
    cj["phi"] = core::to_string(c.phi);
    cj["beta"] = c.beta;
    cj["band_scale"] = c.band_scale;
    cj["noise"] = c.noise;
    nlohmann::ordered_json armj = nlohmann::ordered_json::object();
    for (std::size_t a = 0; a < arms.size(); ++a) {
      nlohmann::ordered_json aj = nlohmann::ordered_json::object();
      for (const auto& m : run_metrics()) {
        const summary_stats s = describe(metric_values(res, ci, a, m));
        aj[m.name] = {{"n", s.n}, {"mean", s.mean}, {"sd", s.sd}, {"median", s.median}, {"min", s.min}, {"max", s.max}};
      }
      armj[arms[a].name] = aj;
    }
    cj["arms"] = armj;
    cj["greedy"] = greedy_json(res, ci, arms);
    nlohmann::ordered_json tests = nlohmann::ordered_json::array();
    for (std::size_t x = 0; x < arms.size(); ++x) {
      for (std::size_t y = x + 1; y < arms.size(); ++y) {
        nlohmann::ordered_json tj;
        tj["a"] = arms[x].name;
        tj["b"] = arms[y].name;
        nlohmann::ordered_json per = nlohmann::ordered_json::object();
        for (const auto& m : run_metrics()) {
          const auto va = metric_values(res, ci, x, m);
          const auto vb = metric_values(res, ci, y, m);
          const test_result w = wilcoxon_signed_rank(va, vb);
          const test_result mw = mann_whitney_u(va, vb);
          per[m.name] = {{"mean_diff_b_minus_a", describe(vb).mean - describe(va).mean},
                         {"wilcoxon_p", w.p},
                         {"wilcoxon_exact", w.exact},
                         {"wilcoxon_n", w.n},
                         {"wilcoxon_note", w.note},
                         {"mannwhitney_p", mw.p},
                         {"mannwhitney_exact", mw.exact},
                         {"mannwhitney_u", mw.statistic}};
        }
        tj["metrics"] = per;
        tests.push_back(tj);
      }
    }
    cj["tests"] = tests;
    const win_verdict v = judge(spec, res, ci);
    nlohmann::ordered_json vj;
    vj["applicable"] = v.applicable;
    vj["baseline"] = v.baseline;
    nlohmann::ordered_json cands = nlohmann::ordered_json::array();
    for (const win_candidate& w : v.candidates) {
      cands.push_back({{"arm", w.arm},
                       {"mean", w.mean},
                       {"baseline_mean", w.baseline_mean},
                       {"wilcoxon_p", w.p},
                       {"holm_p", w.p_holm},
                       {"forward_ratio", w.forward_ratio},
                       {"distance_ratio", w.distance_ratio},
                       {"win", w.win},
                       {"reason", w.reason}});
    }
    vj["candidates"] = cands;
    cj["verdict"] = vj;
    conds.push_back(cj);
  }
  j["conditions"] = conds;
  // The decision: arms that win on every condition of the validation world.
  nlohmann::ordered_json winners = nlohmann::ordered_json::array();
  bool judged = false;
  std::vector<std::string> names;
  names.reserve(arms.size());
  for (const arm_def& a : arms) names.push_back(a.name);
  std::vector<int> wins(arms.size(), 0);
  int validation_conditions = 0;
  for (std::size_t ci = 0; ci < spec.conditions.size(); ++ci) {
    if (spec.conditions[ci].world != spec.win.validation_world) continue;
    const win_verdict v = judge(spec, res, ci);
    if (!v.applicable) continue;
    judged = true;
    ++validation_conditions;
    for (const win_candidate& c : v.candidates) {
      for (std::size_t a = 0; a < arms.size(); ++a) {
        if (names[a] == c.arm && c.win) ++wins[a];
      }
    }
  }
  for (std::size_t a = 0; a < arms.size(); ++a) {
    if (judged && wins[a] == validation_conditions) winners.push_back(names[a]);
  }
  j["decision"] = {{"validation_world", spec.win.validation_world}, {"judged", judged}, {"winners", winners}};
  return j.dump(2) + "\n";
}

namespace {

void print_greedy(std::ostream& os, const experiment_result& res, std::size_t ci, const std::vector<arm_def>& arms) {
  const std::size_t ref = reference_arm(arms);
  os << "greedy evaluation (" << (ref < arms.size() ? "x teacher: the arm's mean / the teacher arm's" : "add --variant teacher for ratios to the teacher") << "):\n";
  char line[256];
  (void)std::snprintf(line, sizeof line, "  %-22s", "arm");
  os << line;
  for (const greedy_figure& f : greedy_figures) {
    (void)std::snprintf(line, sizeof line, " %21s", f.key);
    os << line;
  }
  os << "  goals (coll<=2 pinned=0 dist>=0.7 cov>=0.6 learn>=25/30)\n";
  for (std::size_t a = 0; a < arms.size(); ++a) {
    (void)std::snprintf(line, sizeof line, "  %-22s", arms[a].name.c_str());
    os << line;
    for (const greedy_figure& f : greedy_figures) {
      const metric_def* m = find_metric(f.metric);
      const double mean = mean_of(metric_values(res, ci, a, *m));
      std::string cell = fmt(mean, f.prec);
      if (ref < arms.size() && a != ref) {
        const double t = mean_of(metric_values(res, ci, ref, *m));
        cell += t != 0.0 ? " (x" + fmt(mean / t, 2) + ")" : " (x -)";
      }
      (void)std::snprintf(line, sizeof line, " %21s", cell.c_str());
      os << line;
    }
    if (a != ref) {
      const goal_check g = check_goals(res, ci, a, ref < arms.size() ? ref : static_cast<std::size_t>(-1), goal_rule{});
      auto mark = [](bool ok) { return ok ? "ok" : "NO"; };
      os << "  " << mark(g.collisions) << " " << mark(g.no_pinned) << " "
         << (g.has_reference ? mark(g.distance) : "-") << " " << (g.has_reference ? mark(g.coverage) : "-") << " "
         << mark(g.learning) << " (" << g.improved_seeds << "/" << g.seeds << ")" << (g.all ? "  ALL MET" : "");
    }
    os << "\n";
  }
}

}  // namespace

void print_summary(std::ostream& os, const experiment_spec& spec, const experiment_result& res) {
  const std::vector<arm_def> arms = arm_list(spec);
  for (std::size_t ci = 0; ci < spec.conditions.size(); ++ci) {
    os << "\n== " << spec.conditions[ci].label() << "  (" << spec.seeds << " paired seeds, mean ± sd)\n";
    char line[256];
    (void)std::snprintf(line, sizeof line, "%-30s", "metric");
    os << line;
    for (const arm_def& a : arms) {
      (void)std::snprintf(line, sizeof line, " %22s", a.name.c_str());
      os << line;
    }
    const bool pair = arms.size() >= 2;
    if (pair) os << "   Wilcoxon p  M-W U p";
    os << "\n";
    for (const auto& m : run_metrics()) {
      (void)std::snprintf(line, sizeof line, "%-30s", m.name);
      os << line;
      const int prec = std::string(m.name).find("fraction") != std::string::npos ||
                               std::string(m.name).find("phi") != std::string::npos ||
                               std::string(m.name).find("per_m") != std::string::npos
                           ? 3
                           : 1;
      for (std::size_t a = 0; a < arms.size(); ++a) {
        const summary_stats s = describe(metric_values(res, ci, a, m));
        const std::string cell = fmt(s.mean, prec) + " ± " + fmt(s.sd, prec);
        (void)std::snprintf(line, sizeof line, " %22s", cell.c_str());
        os << line;
      }
      if (pair) {
        const auto va = metric_values(res, ci, 0, m);
        const auto vb = metric_values(res, ci, 1, m);
        (void)std::snprintf(line, sizeof line, "   %10s %8s", fmt_p(wilcoxon_signed_rank(va, vb).p).c_str(),
                      fmt_p(mann_whitney_u(va, vb).p).c_str());
        os << line;
      }
      os << "\n";
    }
    print_greedy(os, res, ci, arms);
    const win_verdict v = judge(spec, res, ci);
    if (v.applicable) {
      os << "win rule (" << spec.win.metric << ", Holm p < " << format_double(spec.win.alpha) << " vs baseline "
         << v.baseline << ", forward and distance >= " << format_double(100.0 * (1.0 - spec.win.tolerance))
         << "% of it):\n";
      for (const win_candidate& c : v.candidates) {
        (void)std::snprintf(line, sizeof line, "  %-22s %9.3f vs %9.3f  p %-9s Holm %-9s fwd x%.2f dist x%.2f  %s\n",
                      c.arm.c_str(), c.mean, c.baseline_mean, fmt_p(c.p).c_str(), fmt_p(c.p_holm).c_str(),
                      c.forward_ratio, c.distance_ratio, c.win ? "WIN" : c.reason.c_str());
        os << line;
      }
    }
  }
  if (arms.size() > 2) os << "(p-values compare the first two arms; summary.json has every pair)\n";
}

}  // namespace rprime::experiment
