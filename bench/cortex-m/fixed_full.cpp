// fixed_float_probe's full-telemetry fixed-point run (see probe_run.hpp).
#include "probe_run.hpp"
#include "rprime/core/controller.hpp"

namespace rprime::probe_bench {

namespace {
core::paper_controller g_fixed;  // telemetry::full
}  // namespace

std::uint32_t g_full_crc = 0;
std::int64_t g_full_rho_raw = 0;

fixed_result run_fixed_full(const cortex_m::insn_counter& counter) {
  core::agent_config cfg{};
  cfg.seed = seed;
  if (g_fixed.configure(cfg) != core::status::ok) return {};
  fixed_result r;
  r.s = run("fixed", g_fixed, counter, true);
  g_full_crc = g_fixed.table_crc();
  g_full_rho_raw = g_fixed.rho_raw().raw;
  r.ok = true;
  return r;
}

}  // namespace rprime::probe_bench
