#include "rprime/experiment/variants.hpp"

#include "rprime/core/turn_encoder.hpp"

namespace rprime::experiment {
namespace {

void algo_r(run_spec& r) { r.agent.algo = core::algorithm::r; }
void algo_rprime(run_spec& r) { r.agent.algo = core::algorithm::rprime; }
void algo_q(run_spec& r) { r.agent.algo = core::algorithm::q; }
void algo_qprime(run_spec& r) { r.agent.algo = core::algorithm::qprime; }
void rprime_acted(run_spec& r) {
  algo_rprime(r);
  r.agent.phi = core::phi_source::acted;
}
void qprime_acted(run_spec& r) {
  algo_qprime(r);
  r.agent.phi = core::phi_source::acted;
}

// Chosen a priori, never tuned on the holdout world (docs/EXPERIMENTS.md):
// rho_init = the spin reward, what a policy that only spins safely earns;
// beta_anneal tau = 1000 updates, so the paper's beta 0.001 falls to ~1e-4
// by the end of 10000 steps (the rate the beta sweep found better).
constexpr double rho_init_value = 50.0;
constexpr std::uint32_t beta_anneal_tau = 1000;

void diffq(run_spec& r) { r.agent.algo = core::algorithm::diffq; }
void diffqprime(run_spec& r) { r.agent.algo = core::algorithm::diffqprime; }
void rprime_phi2(run_spec& r) {
  algo_rprime(r);
  r.agent.phi_power = 2;
}
void qprime_phi2(run_spec& r) {
  algo_qprime(r);
  r.agent.phi_power = 2;
}
void r_rho_init(run_spec& r) {
  algo_r(r);
  r.agent.rho_init = core::q16::from_double(rho_init_value);
}
void rprime_rho_init(run_spec& r) {
  algo_rprime(r);
  r.agent.rho_init = core::q16::from_double(rho_init_value);
}
void r_beta_anneal(run_spec& r) {
  algo_r(r);
  r.agent.beta_anneal = beta_anneal_tau;
}
void rprime_beta_anneal(run_spec& r) {
  algo_rprime(r);
  r.agent.beta_anneal = beta_anneal_tau;
}

// Fuzzy state interpolation (Glorennec/Jouffe), all neighbour states.
template <void (*Base)(run_spec&)>
void interp(run_spec& r) {
  Base(r);
  r.agent.interpolate = true;
}
// The paper's future work: seven independent discs, 4^7 + 1 states.
template <void (*Base)(run_spec&)>
void seven(run_spec& r) {
  Base(r);
  r.encoder = encoder_kind::seven;
}
// Seven discs, interpolated over the 8 heaviest of up to 128 neighbours.
template <void (*Base)(run_spec&)>
void seven_interp8(run_spec& r) {
  seven<Base>(r);
  r.agent.interpolate = true;
  r.agent.prune = 8;
}

// The recommended learner (docs/EXPERIMENTS.md, "A learner that roams"):
// Q' (r' = phi * r, gamma 0.9) on the paper's three signals plus the turn
// in progress (195 states), every step shielded (no forward into a nearest
// front, backward only on a bump, no spin reversing the turn), spins
// rewarded 0 instead of 50 (a safe spin must not pay for ever), epsilon
// falling from 0.1 to 0.01 over 20000 learning steps. The other rewards,
// alpha, gamma and the bands are the paper's.
void recommended(run_spec& r) {
  r.encoder = encoder_kind::turn;
  const core::agent_config c = core::roaming_config();  // the roaming firmware's too
  r.agent.algo = c.algo;
  r.agent.rewards.spin_right = c.rewards.spin_right;
  r.agent.rewards.spin_left = c.rewards.spin_left;
  r.agent.epsilon_final = c.epsilon_final;
  r.agent.epsilon_decay = c.epsilon_decay;
}

// The recommended learner with the shield plan: rules `Learn` while
// learning and `Eval` in the greedy evaluation (the teacher phase keeps every
// rule), and the recovery in progress in the state as `Rec` says
// (docs/EXPERIMENTS.md, "Learning through the shield").
template <std::uint8_t Learn, std::uint8_t Eval, shield_plan::recovery Rec>
void roam_plan(run_spec& r) {
  recommended(r);
  r.shield.learn = Learn;
  r.shield.eval = Eval;
  r.shield.recovery_state = Rec;
}
constexpr std::uint8_t rules_open = shield_learning;  // no rule against a collision: the default's learning steps
// roam-open with epsilon held at 0.1: whether the fall of the learning
// collisions is the table's learning or the falling exploration.
void roam_open_constant_epsilon(run_spec& r) {
  roam_plan<rules_open, shield_all, shield_plan::recovery::hidden>(r);
  r.agent.epsilon_final = r.agent.epsilon;
  r.agent.epsilon_decay = 0;
}
constexpr std::uint8_t rules_no_recovery = shield_all & ~shield_recovery;

// The reference arm: the teacher drives the learning phase and the evaluation.
void teacher_arm(run_spec& r) { r.teacher_drives = true; }

constexpr std::string_view reflex_suffix = "+reflex";

}  // namespace

const std::vector<variant_def>& variants() {
  static const std::vector<variant_def> defs{
      {"default",
       "the recommended learner: Q' on the three signals + turn memory (195 states), shielded steps, spins "
       "rewarded 0, epsilon 0.1 -> 0.01 over 20000 steps",
       recommended},
      {"r", "R-learning (average reward), as published", algo_r, arm_role::baseline},
      {"rprime", "R'-learning: R with r' = phi * r, phi of the state reached (the paper's, Fig. 6)", algo_rprime},
      {"q", "Q-learning (discounted, gamma), as published", algo_q, arm_role::baseline},
      {"qprime", "Q': Q with r' = phi * r, phi of the state reached", algo_qprime},
      {"rprime-acted", "R' with phi of the state acted in", rprime_acted},
      {"qprime-acted", "Q' with phi of the state acted in", qprime_acted},
      {"r-interp", "R with fuzzy state interpolation (update and values shared by membership)", interp<algo_r>},
      {"rprime-interp", "R' with fuzzy state interpolation", interp<algo_rprime>},
      {"q-interp", "Q with fuzzy state interpolation", interp<algo_q>},
      {"qprime-interp", "Q' with fuzzy state interpolation", interp<algo_qprime>},
      {"diffq-interp", "Differential Q with fuzzy state interpolation", interp<diffq>},
      {"rprime-seven", "R' on seven independent discs (4^7 + 1 states, host only)", seven<algo_rprime>},
      {"q-seven", "Q on seven independent discs (4^7 + 1 states, host only)", seven<algo_q>},
      {"rprime-seven-interp8", "R' on seven discs, interpolated over the 8 heaviest neighbour states", seven_interp8<algo_rprime>},
      {"q-seven-interp8", "Q on seven discs, interpolated over the 8 heaviest neighbour states", seven_interp8<algo_q>},
      {"rprime-phi2", "R' with r' = phi^2 * r", rprime_phi2},
      {"qprime-phi2", "Q' with r' = phi^2 * r", qprime_phi2},
      {"diffq", "Differential Q-learning (Wan, Naik & Sutton 2021): rho from the TD error", diffq},
      {"diffqprime", "Differential Q with r' = phi * r", diffqprime},
      {"r-rho-init", "R with rho starting at 50 (the spin reward) instead of 0", r_rho_init},
      {"rprime-rho-init", "R' with rho starting at 50", rprime_rho_init},
      {"r-beta-anneal", "R with the rho rate annealed: beta / (1 + t/1000)", r_beta_anneal},
      {"rprime-beta-anneal", "R' with the rho rate annealed: beta / (1 + t/1000)", rprime_beta_anneal},
      {"roam-open", "research: learning without the collision rules (front, side, recovery), evaluation shielded: "
       "the default's plan, spelled out (the same tables)",
       roam_plan<rules_open, shield_all, shield_plan::recovery::hidden>, arm_role::candidate, true},
      {"shielded-learning", "research: the default with every shield rule while learning too (it meets almost no "
       "collision to learn from)",
       roam_plan<shield_all, shield_all, shield_plan::recovery::hidden>, arm_role::candidate, true},
      {"roam-open-eps", "research: roam-open with epsilon constant at 0.1", roam_open_constant_epsilon,
       arm_role::candidate, true},
      {"roam-open-rs", "research: roam-open with the recovery in progress in the state (390 states)",
       roam_plan<rules_open, shield_all, shield_plan::recovery::doubled>, arm_role::candidate, true},
      {"roam-open-rs-bare", "research: roam-open-rs evaluated without the collision rules (the shield only in the teacher phase)",
       roam_plan<rules_open, rules_open, shield_plan::recovery::doubled>, arm_role::candidate, true},
      {"roam-norecov", "research: default, learning without the recovery rule; evaluation shielded",
       roam_plan<rules_no_recovery, shield_all, shield_plan::recovery::hidden>, arm_role::candidate, true},
      {"roam-norecov-rs", "research: roam-norecov with the recovery in progress in the state (390 states)",
       roam_plan<rules_no_recovery, shield_all, shield_plan::recovery::doubled>, arm_role::candidate, true},
      {"roam-norecov-rs-bare", "research: roam-norecov-rs evaluated without the recovery rule (the recovery learned only)",
       roam_plan<rules_no_recovery, rules_no_recovery, shield_plan::recovery::doubled>, arm_role::candidate, true},
      {"roam-norecov-rm", "research: roam-norecov with the memory none / spinning / recovering (195 states)",
       roam_plan<rules_no_recovery, shield_all, shield_plan::recovery::merged>, arm_role::candidate, true},
      {"roam-open-rm", "research: roam-open with the memory none / spinning / recovering (195 states)",
       roam_plan<rules_open, shield_all, shield_plan::recovery::merged>, arm_role::candidate, true},
      {"teacher", "reference arm: the scripted teacher drives learning and evaluation, from the same start poses", teacher_arm,
       arm_role::reference},
  };
  return defs;
}

void arm_def::apply(run_spec& r) const {
  if (variant != nullptr) variant->apply(r);
  r.safety_reflex = reflex;
}

bool arm_def::is_reference() const { return variant != nullptr && variant->role == arm_role::reference; }

bool arm_def::is_baseline() const { return variant != nullptr && variant->role == arm_role::baseline && !reflex; }

bool arm_def::is_candidate() const {
  return variant != nullptr && variant->role == arm_role::candidate && !reflex;
}

posix::result<void> parse_arm(std::string_view name, arm_def& out) {
  out = arm_def{};
  out.name = std::string(name);
  std::string_view base = name;
  if (base.size() > reflex_suffix.size() && base.substr(base.size() - reflex_suffix.size()) == reflex_suffix) {
    out.reflex = true;
    base.remove_suffix(reflex_suffix.size());
  }
  for (const variant_def& v : variants()) {
    if (base == v.name) {
      out.variant = &v;
      return {};
    }
  }
  return posix::error{"variant '" + std::string(name) + "': not one of " + variant_names() +
                      " (each optionally +reflex)"};
}

std::string variant_names() {
  std::string s;
  for (const variant_def& v : variants()) {
    if (!s.empty()) s += ", ";
    s += v.name;
  }
  return s;
}

}  // namespace rprime::experiment
