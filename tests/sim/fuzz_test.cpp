// Malformed world and map files never crash the loaders: each mutation
// either loads (and then simulates) or yields an error with a message and
// a line inside the file.
#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "rprime/sim/loader.hpp"
#include "rprime/sim/rng.hpp"
#include "rprime/sim/simulator.hpp"

using namespace rprime::sim;

namespace {

std::string read(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string mutate(std::string s, rng& r) {
  const char alphabet[] = "[]{}=,.\"#-+0123456789 \nabcxyz_eE";
  const int edits = 1 + static_cast<int>(r.uniform() * 4);
  for (int e = 0; e < edits && !s.empty(); ++e) {
    const auto at = static_cast<std::size_t>(r.uniform() * static_cast<double>(s.size()));
    const char c = alphabet[static_cast<std::size_t>(r.uniform() * (sizeof alphabet - 1))];
    switch (static_cast<int>(r.uniform() * 3)) {
      case 0: s.erase(at, 1); break;
      case 1: s.insert(at, 1, c); break;
      default: s[at] = c; break;
    }
  }
  return s;
}

void exercise(const world& w, std::uint64_t seed) {
  if (!simulator::check(w, robot_config{}).empty()) return;
  simulator sim(w, robot_config{}, seed);
  sim.command(rprime::core::action::forward);
  for (int i = 0; i < 20; ++i) {
    (void)sim.advance(100);
    (void)sim.sense();
  }
}

}  // namespace

TEST_CASE("mutated TOML worlds load or fail cleanly", "[sim][files][fuzz]") {
  const std::string base = read(std::filesystem::path(RPRIME_TEST_DATA_DIR) / "two_rooms.toml");
  REQUIRE_FALSE(base.empty());
  const auto lines = static_cast<std::uint32_t>(std::count(base.begin(), base.end(), '\n') + 8);
  rng r(2024);
  int failures = 0;
  for (int i = 0; i < 1500; ++i) {
    const std::string text = mutate(base, r);
    const load_result<world> w = parse_world_toml(text, "fuzz.toml");
    if (w.ok()) {
      exercise(w.value(), static_cast<std::uint64_t>(i));
      continue;
    }
    ++failures;
    INFO(text);
    REQUIRE_FALSE(w.error().message.empty());
    REQUIRE(w.error().file == "fuzz.toml");
    REQUIRE(w.error().line <= lines);
  }
  CHECK(failures > 300);  // the mutations do break files
}

TEST_CASE("mutated .map files load or fail cleanly", "[sim][files][fuzz]") {
  const std::string base = read(std::filesystem::path(RPRIME_TEST_DATA_DIR) / "small.map");
  REQUIRE_FALSE(base.empty());
  rng r(7);
  int failures = 0;
  for (int i = 0; i < 1500; ++i) {
    const std::string text = mutate(base, r);
    const load_result<world> w = parse_map(text, "fuzz.map");
    if (w.ok()) {
      exercise(w.value(), static_cast<std::uint64_t>(i));
      continue;
    }
    ++failures;
    REQUIRE_FALSE(w.error().message.empty());
  }
  CHECK(failures > 100);
}
