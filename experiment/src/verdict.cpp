// The win rule and the roaming goals (experiment.hpp: judge, check_goals).
#include <algorithm>
#include <cstdint>

#include "rprime/experiment/csv.hpp"
#include "rprime/experiment/experiment.hpp"
#include "rprime/experiment/stats.hpp"

namespace rprime::experiment {
namespace {

double mean_of(const std::vector<double>& v) { return describe(v).mean; }

// The learning goal's seeds: runs whose last 2000 learning steps had fewer
// collision steps than their first 2000.
std::size_t improved_seeds(const experiment_result& res, std::size_t ci, std::size_t arm) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < res.keys.size(); ++i) {
    if (res.keys[i].condition != ci || res.keys[i].arm != arm) continue;
    n += res.outcomes[i].learn_tail_collisions < res.outcomes[i].learn_head_collisions ? 1 : 0;
  }
  return n;
}


}  // namespace

win_verdict judge(const experiment_spec& spec, const experiment_result& res, std::size_t ci) {
  win_verdict v;
  const std::vector<arm_def> arms = arm_list(spec);
  const metric_def* metric = find_metric(spec.win.metric);
  const metric_def* fwd = find_metric("learn_forward_fraction");
  const metric_def* dist = find_metric("learn_distance_m");
  if (metric == nullptr || fwd == nullptr || dist == nullptr) return v;
  std::size_t base = arms.size();
  for (std::size_t a = 0; a < arms.size(); ++a) {
    if (!arms[a].is_baseline()) continue;
    if (base == arms.size() || mean_of(metric_values(res, ci, a, *metric)) < mean_of(metric_values(res, ci, base, *metric))) base = a;
  }
  if (base == arms.size()) return v;
  v.baseline = arms[base].name;
  const auto bm = metric_values(res, ci, base, *metric);
  const double bf = mean_of(metric_values(res, ci, base, *fwd));
  const double bd = mean_of(metric_values(res, ci, base, *dist));
  std::vector<double> raw;
  for (std::size_t a = 0; a < arms.size(); ++a) {
    if (!arms[a].is_candidate()) continue;
    win_candidate c;
    c.arm = arms[a].name;
    const auto cm = metric_values(res, ci, a, *metric);
    c.mean = mean_of(cm);
    c.baseline_mean = mean_of(bm);
    c.p = wilcoxon_signed_rank(cm, bm).p;
    c.forward_ratio = bf > 0.0 ? mean_of(metric_values(res, ci, a, *fwd)) / bf : 0.0;
    c.distance_ratio = bd > 0.0 ? mean_of(metric_values(res, ci, a, *dist)) / bd : 0.0;
    raw.push_back(c.p);
    v.candidates.push_back(c);
  }
  const std::vector<double> adj = holm_adjust(raw);
  const double floor_ratio = 1.0 - spec.win.tolerance;
  for (std::size_t i = 0; i < v.candidates.size(); ++i) {
    win_candidate& c = v.candidates[i];
    c.p_holm = adj[i];
    if (!(c.mean < c.baseline_mean)) {
      c.reason = "not lower than " + v.baseline;
    } else if (!(c.p_holm < spec.win.alpha)) {
      c.reason = "Holm p >= " + format_double(spec.win.alpha);
    } else if (c.forward_ratio < floor_ratio) {
      c.reason = "forward fraction more than " + format_double(100.0 * spec.win.tolerance) + "% below " + v.baseline;
    } else if (c.distance_ratio < floor_ratio) {
      c.reason = "distance more than " + format_double(100.0 * spec.win.tolerance) + "% below " + v.baseline;
    } else {
      c.win = true;
    }
  }
  v.applicable = !v.candidates.empty();
  return v;
}



goal_check check_goals(const experiment_result& res, std::size_t ci, std::size_t arm, std::size_t reference,
                       const goal_rule& rule) {
  goal_check g;
  const metric_def* coll = find_metric("eval_collisions_per_1000");
  const metric_def* pinned = find_metric("eval_pinned");
  const metric_def* metres = find_metric("eval_metres_per_1000");
  const metric_def* cells = find_metric("eval_coverage_cells");
  const std::vector<double> c = metric_values(res, ci, arm, *coll);
  g.seeds = c.size();
  g.collisions_per_1000 = mean_of(c);
  for (double v : metric_values(res, ci, arm, *pinned)) g.pinned_episodes += static_cast<std::uint64_t>(v);
  g.improved_seeds = improved_seeds(res, ci, arm);
  g.collisions = g.collisions_per_1000 <= rule.max_collisions_per_1000;
  g.no_pinned = g.pinned_episodes == 0;
  g.learning = g.seeds > 0 && static_cast<double>(g.improved_seeds) >= rule.min_improved_share * static_cast<double>(g.seeds) - 1e-9;
  g.has_reference = reference != arm && reference != static_cast<std::size_t>(-1) &&
                    std::any_of(res.keys.begin(), res.keys.end(), [&](const run_key& k) { return k.arm == reference; });
  if (g.has_reference) {
    const double tm = mean_of(metric_values(res, ci, reference, *metres));
    const double tc = mean_of(metric_values(res, ci, reference, *cells));
    g.distance_ratio = tm > 0.0 ? mean_of(metric_values(res, ci, arm, *metres)) / tm : 0.0;
    g.coverage_ratio = tc > 0.0 ? mean_of(metric_values(res, ci, arm, *cells)) / tc : 0.0;
    g.distance = g.distance_ratio >= rule.min_distance_to_teacher;
    g.coverage = g.coverage_ratio >= rule.min_coverage_to_teacher;
  }
  g.all = g.collisions && g.no_pinned && g.learning && g.has_reference && g.distance && g.coverage;
  return g;
}


}  // namespace rprime::experiment
