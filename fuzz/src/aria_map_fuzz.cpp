// Fuzz target: the ARIA / MobileSim .map importer (sim/world parse_map),
// then a short simulation of an accepted map (sim_check.hpp). Checks
// beyond "no crash": a refusal has a message and a line inside the text;
// an accepted map has at least one wall, and its home (if any) is within
// the coordinate limit.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "fuzz_util.hpp"
#include "rprime/sim/loader.hpp"
#include "sim_check.hpp"

// NOLINTNEXTLINE(readability-identifier-naming): the entry point libFuzzer calls
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace rprime;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const sim::load_result<sim::world> w = sim::parse_map(text, "fuzz.map");
  if (!w.ok()) {
    fuzz::check(!w.error().message.empty(), "a refused map without a message");
    std::size_t lines = 1;
    for (const char c : text) lines += c == '\n' ? 1 : 0;
    fuzz::check(w.error().line <= lines, "a refused map's error line is past the end of the text");
    return 0;
  }
  fuzz::check(!w.value().edges().empty(), "an accepted map without walls");
  if (w.value().home) {
    fuzz::check(std::fabs(w.value().home->x) <= sim::max_coordinate_mm &&
                    std::fabs(w.value().home->y) <= sim::max_coordinate_mm,
                "an accepted map's home beyond the coordinate limit");
  }
  fuzz::run_briefly(w.value(), sim::robot_config{});
  return 0;
}
