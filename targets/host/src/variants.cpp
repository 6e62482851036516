#include "rprime/host/variants.hpp"

namespace rprime::host {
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

constexpr std::string_view reflex_suffix = "+reflex";

}  // namespace

const std::vector<variant_def>& variants() {
  static const std::vector<variant_def> defs{
      {"r", "R-learning (average reward), as published", algo_r},
      {"rprime", "R'-learning: R with r' = phi * r, phi of the state reached (the paper's, Fig. 6)", algo_rprime},
      {"q", "Q-learning (discounted, gamma), as published", algo_q},
      {"qprime", "Q': Q with r' = phi * r, phi of the state reached", algo_qprime},
      {"rprime-acted", "R' with phi of the state acted in", rprime_acted},
      {"qprime-acted", "Q' with phi of the state acted in", qprime_acted},
  };
  return defs;
}

void arm_def::apply(run_spec& r) const {
  if (variant != nullptr) variant->apply(r);
  r.safety_reflex = reflex;
}

bool parse_arm(std::string_view name, arm_def& out, std::string& error) {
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
      return true;
    }
  }
  error = "variant '" + std::string(name) + "': not one of " + variant_names() + " (each optionally +reflex)";
  return false;
}

std::string variant_names() {
  std::string s;
  for (const variant_def& v : variants()) {
    if (!s.empty()) s += ", ";
    s += v.name;
  }
  return s;
}

}  // namespace rprime::host
