// Fuzz target: the TOML world loader (sim/world parse_world_toml), then a
// short simulation of whatever it accepts (sim_check.hpp). A `map = ...`
// key resolves against the shipped worlds' directory, so imports of the
// shipped .map files are reached too. Checks beyond "no crash": a refusal
// names a line inside the text (or 0) and says what is wrong.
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
  const sim::load_result<sim::world> w = sim::parse_world_toml(text, "fuzz.toml", RPRIME_FUZZ_WORLDS_DIR);
  if (!w.ok()) {
    const sim::load_error& e = w.error();
    fuzz::check(!e.message.empty(), "a refused world without a message");
    fuzz::check(e.file == "fuzz.toml" || e.message.find("map") != std::string::npos,
                "a refused world names another file");
    std::size_t lines = 1;
    for (const char c : text) lines += c == '\n' ? 1 : 0;
    fuzz::check(e.line <= lines + 1, "a refused world's error line is past the end of the text");
    return 0;
  }
  fuzz::run_briefly(w.value(), sim::robot_config{});
  return 0;
}
