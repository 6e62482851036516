// Fuzz target: the TOML robot loader (sim/world parse_robot_toml), then a
// short simulation of an accepted robot in a small room (sim_check.hpp).
// Checks beyond "no crash": a refusal has a message; an accepted robot
// passes robot validation, its action velocities are within its limits.
#include <cstdlib>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "fuzz_util.hpp"
#include "rprime/sim/loader.hpp"
#include "sim_check.hpp"
#include "sim_room.hpp"

// NOLINTNEXTLINE(readability-identifier-naming): the entry point libFuzzer calls
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace rprime;
  static const sim::world w = fuzz::walled_room("fuzz-room", 8000, 6000);
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const sim::load_result<sim::robot_config> r = sim::parse_robot_toml(text, "fuzz.toml");
  if (!r.ok()) {
    fuzz::check(!r.error().message.empty(), "a refused robot without a message");
    return 0;
  }
  const sim::robot_config& rc = r.value();
  fuzz::check(sim::validate(rc).empty(), "an accepted robot fails validate()");
  for (const core::action a : {core::action::forward, core::action::spin_right, core::action::spin_left, core::action::backward}) {
    const hal::velocity v = rc.actions.of(a);
    fuzz::check(std::abs(v.v_mm_s) <= rc.max_speed_mm_s && std::abs(v.omega_deg_s) <= rc.max_turn_deg_s,
                "an accepted robot's action exceeds its limits");
  }
  fuzz::run_briefly(w, rc);
  return 0;
}
