#include <catch2/catch.hpp>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "rprime/sim/loader.hpp"
#include "rprime/sim/simulator.hpp"

using namespace rprime::sim;
using Catch::Contains;

namespace {

const std::filesystem::path data_dir = RPRIME_TEST_DATA_DIR;

// The error of a load that must fail.
template <class T>
load_error error_of(const load_result<T>& r) {
  REQUIRE_FALSE(r.ok());
  return r.error();
}

// Parses `text` as a world and returns the error it must produce.
load_error world_error(const std::string& text) { return error_of(parse_world_toml(text, "w.toml")); }

const std::string square = R"(
[[wall]]
points = [[0, 0], [3000, 0], [3000, 3000], [0, 3000]]
closed = true
)";

// Inside small.map's closed box (x 2500..4500, y 2500..3800 mm, open bounds).
bool in_small_map_box(const pose& p) { return p.x_mm > 2500 && p.x_mm < 4500 && p.y_mm > 2500 && p.y_mm < 3800; }

// A world text that must fail to load: at `line` (0: any line), with a
// message that contains each of `says`.
struct bad_world {
  const char* what;
  std::string text;
  std::uint32_t line;
  std::vector<std::string> says;
};

}  // namespace

TEST_CASE("a valid TOML world loads every shape and setting", "[sim][files]") {
  const load_result<world> r = load_world(data_dir / "two_rooms.toml");
  REQUIRE(r.ok());
  const world& w = r.value();
  CHECK(w.name == "two-rooms");
  CHECK(w.segments().size() == 4 + 1 + 1);
  CHECK(w.boxes().size() == 2);
  CHECK(w.edges().size() == 6 + 8);
  CHECK(w.circles().size() == 1);
  REQUIRE(w.dynamics().size() == 1);
  CHECK(w.dynamics()[0].name == "walker");
  CHECK(w.dynamics()[0].speed_mm_s == 300.0);
  CHECK_FALSE(w.dynamics()[0].loop);
  REQUIRE(w.home.has_value());
  CHECK(w.home->x == 1000.0);
  CHECK(w.sonar.noise_fraction == 0.02);
  CHECK(w.sonar.rays == 3);
  CHECK_FALSE(w.sonar.dropout.has_value());
  CHECK(w.boxes()[1].center == vec2{6500, 750});
  CHECK(w.boxes()[0].angle_rad == Approx(deg_to_rad(30)));
  CHECK(w.bounds().max == vec2{8000, 4000});
  simulator sim(w, robot_config{}, 1);
  CHECK(sim.sonar().rays == 3);
  CHECK(sim.start_pose_found());
}

TEST_CASE("errors name the file and the line", "[sim][files]") {
  const load_result<world> r = load_world(data_dir / "bad_radius.toml");
  REQUIRE_FALSE(r.ok());
  CHECK(r.error().line == 8);
  CHECK_THAT(r.error().file, Contains("bad_radius.toml"));
  CHECK_THAT(r.error().message, Contains("radius_mm"));
  CHECK_THAT(r.error().to_string(), Contains("bad_radius.toml:8:"));
}

TEST_CASE("invalid worlds: each mistake is reported at its line", "[sim][files]") {
  const std::vector<bad_world> cases = {
      {"TOML syntax", square + "\n[[box]]\ncenter = [1, 2\n", 7, {}},
      {"unknown key", square + "\n[[circle]]\ncenter = [1, 2]\nradius = 5\n", 8, {"unknown key 'radius'", "radius_mm"}},
      {"wrong type", square + "\n[[circle]]\ncenter = [1, 2]\nradius_mm = \"big\"\n", 8, {"expected a number"}},
      {"a point that is not [x, y]", square + "\n[[box]]\ncenter = [1, 2, 3]\nsize = [1, 1]\n", 7, {}},
      {"missing required key", square + "\n[[box]]\ncenter = [1, 2]\n", 6, {"box[0].size: missing"}},
      {"zero-length wall", "[[wall]]\npoints = [[0, 0], [0, 0]]\n", 2, {}},
      {"sonar value out of range", square + "\n[sonar]\nrays = 0\n", 7, {"sonar.rays"}},
      {"person with both a path and a random walk",
       square + "\n[[person]]\npath = [[1, 1], [2, 2]]\nrandom_walk = { min = [0, 0], max = [900, 900] }\n",
       6,
       {}},
      {"random walk area too small for the person",
       square + "\n[[person]]\nrandom_walk = { min = [0, 0], max = [400, 400] }\n",
       7,
       {"too small"}},
      {"a person's route through a wall",
       square + "\n[[wall]]\npoints = [[1500, 0], [1500, 2000]]\n\n[[person]]\npath = [[500, 500],\n [2500, 500]]\n",
       10,
       {"person[0].path[0]"}},
      {"a person starting inside a pillar",
       square + "\n[[circle]]\ncenter = [500, 500]\nradius_mm = 100\n\n[[person]]\npath = [[2000, 2000], [500, 600]]\n"
                "loop = false\n",
       11,
       {"person[0].path[1]"}},
      {"a looping route that ends where it starts (a zero-length leg: the person froze there)",
       square + "\n[[person]]\npath = [[500, 500], [1500, 500],\n [500, 500]]\n",
       8,
       {"person[0].path[2]: repeats path[0]"}},
      {"a coordinate beyond 100 km", "[[wall]]\npoints = [[0, 0], [1e12, 0]]\n", 0, {"1e8"}},
      {"a nan coordinate", square + "\n[[circle]]\ncenter = [nan, 0]\nradius_mm = 5\n", 7, {}},
      {"a radius beyond 100 km", square + "\n[[circle]]\ncenter = [0, 0]\nradius_mm = 1e300\n", 6, {}},
      {"an empty world", "name = \"nothing\"\n", 0, {"no walls"}},
  };
  for (const bad_world& c : cases) {
    DYNAMIC_SECTION(c.what) {
      const load_error e = world_error(c.text);
      if (c.line != 0) CHECK(e.line == c.line);
      for (const std::string& part : c.says) CHECK_THAT(e.message, Contains(part));
    }
  }
  SECTION("the same route without loop = false is valid") {
    CHECK(parse_world_toml(square + "\n[[person]]\npath = [[500, 500], [1500, 500], [500, 500]]\nloop = false\n", "t")
              .ok());
  }
}

TEST_CASE("a missing file is a clear error", "[sim][files]") {
  const load_result<world> r = load_world(data_dir / "no_such_world.toml");
  REQUIRE_FALSE(r.ok());
  CHECK_THAT(r.error().to_string(), Contains("no_such_world.toml: no such file"));
}

TEST_CASE("MobileSim .map import reads LINES and the RobotHome cairn", "[sim][files][map]") {
  const load_result<world> r = load_world(data_dir / "small.map");
  REQUIRE(r.ok());
  const world& w = r.value();
  CHECK(w.name == "small");
  CHECK(w.segments().size() == 8);  // the zero-length line is skipped
  REQUIRE(w.home.has_value());
  CHECK(w.home->x == 1000.0);
  CHECK(w.home->y == 1000.0);
  CHECK(w.segments()[4].a == vec2{2500, 2500});  // DATA points are not walls
}

TEST_CASE("start poses in a .map are reachable from home and never inside a closed box", "[sim][files][map]") {
  const load_result<world> r = load_world(data_dir / "small.map");
  REQUIRE(r.ok());
  simulator sim(r.value(), robot_config{}, 9);
  for (int i = 0; i < 500; ++i) {
    const auto p = sim.sample_start_pose();
    REQUIRE(p.ok());
    REQUIRE_FALSE(in_small_map_box(p.value()));
    REQUIRE(p.value().x_mm > 220);
    REQUIRE(p.value().x_mm < 4780);
  }
  // Without a home the closed box is still excluded (largest inner region).
  world no_home = r.value();
  no_home.home.reset();
  simulator sim2(no_home, robot_config{}, 9);
  for (int i = 0; i < 200; ++i) {
    REQUIRE_FALSE(in_small_map_box(sim2.sample_start_pose().value()));
  }
}

TEST_CASE("a home inside the closed box confines start poses to it", "[sim][files][map]") {
  load_result<world> r = load_world(data_dir / "small.map");
  REQUIRE(r.ok());
  world w = r.value();
  w.home = vec2{3500, 3150};
  simulator sim(w, robot_config{}, 2);
  for (int i = 0; i < 100; ++i) {
    REQUIRE(in_small_map_box(sim.sample_start_pose().value()));
  }
}

TEST_CASE("bad .map files are refused at the offending line", "[sim][files][map]") {
  auto err = [](const std::string& text) { return error_of(parse_map(text, "x.map")); };
  CHECK(err("not a map\nLINES\n0 0 1 1\n").line == 1);
  CHECK(err("2D-Map\nLINES\n0 0 1000 0\n0 0 1000\n").line == 4);
  CHECK(err("2D-Map\nLINES\n0 0 1000 zz\n").line == 3);
  CHECK(err("2D-Map\nLINES\n0 0 1000 0\n0 0 1e300 0\n").line == 4);
  CHECK(err("2D-Map\nCairn: RobotHome 1 two 0\nLINES\n0 0 1000 0\n").line == 2);
  CHECK_THAT(err("2D-Map\nDATA\n1 1\n").message, Contains("no LINES"));
  CHECK(parse_map("2D-Map-Ex2\r\nLINES\r\n0 0 1000 0\r\n", "crlf.map").ok());
}

TEST_CASE("a bare word in a .map's LINES is an error at its line, never a new section", "[sim][files][map]") {
  auto err = [](const std::string& text) { return error_of(parse_map(text, "x.map")); };
  const std::string walls = "0 0 4000 0\n4000 0 4000 4000\n4000 4000 0 4000\n0 4000 0 0\n";
  const load_error garbage = err("2D-Map\nLINES\n0 0 4000 0\ngarbage\n4000 0 4000 4000\n");
  CHECK(garbage.line == 4);
  CHECK_THAT(garbage.message, Contains("'garbage'"));
  CHECK(err("2D-Map\nLINES\n0 0 4000 0\n" + std::string(1, '\0') + "\n4000 0 4000 4000\n").line == 4);
  CHECK(err("2D-Map\nLINES\n0 0 4000 0\n" + std::string(3u << 20, 'x') + "\n" + walls).line == 4);
  // Outside LINES, only ARIA's section names start a section.
  CHECK_THAT(err("2D-Map\nWALLS\n" + walls).message, Contains("not a map section"));
  CHECK(err("2D-Map\nLINES\n" + walls + "DATA\n1 1\nrubbish\n").line == 9);
  // ARIA's own sections are read: every wall of LINES, DATA and a scan type's sections skipped.
  const auto ok = parse_map("2D-Map-Ex2\nDATA\n1 1\nSICK_DATA\n2 2\nLINES\n" + walls + "SENSOR_LINES\n5 5 6 6\n", "ok.map");
  REQUIRE(ok.ok());
  CHECK(ok.value().edges().size() == 4);
}

TEST_CASE("a TOML world can import a .map and add to it", "[sim][files][map]") {
  const load_result<world> r = load_world(data_dir / "imports_map.toml");
  REQUIRE(r.ok());
  CHECK(r.value().name == "imported");
  CHECK(r.value().segments().size() == 8);
  CHECK(r.value().boxes().size() == 1);
  CHECK(r.value().home.has_value());
  CHECK(r.value().sonar.specular == true);
  const load_error e = world_error("map = \"nowhere.map\"\n");
  CHECK(e.line == 1);
  CHECK_THAT(e.message, Contains("nowhere.map"));
}

TEST_CASE("robot files: the shipped Pioneer 1 equals the built-in default", "[sim][files][robot]") {
  const load_result<robot_config> r = open_robot("pioneer1");
  REQUIRE(r.ok());
  const robot_config d{};
  CHECK(r.value().radius_mm == d.radius_mm);
  CHECK(r.value().max_speed_mm_s == d.max_speed_mm_s);
  CHECK(r.value().max_turn_deg_s == d.max_turn_deg_s);
  CHECK(r.value().control_period_ms == d.control_period_ms);
  CHECK(r.value().actions.forward == d.actions.forward);
  CHECK(r.value().actions.backward == d.actions.backward);
  CHECK(r.value().actions.spin_left == d.actions.spin_left);
  CHECK(r.value().actions.spin_right == d.actions.spin_right);
  REQUIRE(r.value().sonars.size() == 7);
  for (std::size_t i = 0; i < 7; ++i) {
    CHECK(r.value().sonars[i].x_mm == d.sonars[i].x_mm);
    CHECK(r.value().sonars[i].y_mm == d.sonars[i].y_mm);
    CHECK(r.value().sonars[i].theta_deg == d.sonars[i].theta_deg);
  }
}

TEST_CASE("robot files: values, overrides and errors", "[sim][files][robot]") {
  const auto ok = parse_robot_toml(
      "radius_mm = 200\ncontrol_period_ms = 50\n[actions]\nforward = { v_mm_s = 300 }\n"
      "[sonar]\nnoise_fraction = 0.0\n[[sonars]]\nx_mm = 100\ny_mm = 0\ntheta_deg = 0\n",
      "r.toml");
  REQUIRE(ok.ok());
  CHECK(ok.value().radius_mm == 200.0);
  CHECK(ok.value().control_period_ms == 50);
  CHECK(ok.value().actions.forward == rprime::hal::velocity{300, 0});
  CHECK(ok.value().actions.backward == rprime::hal::velocity{-150, 0});
  CHECK(ok.value().sonars.size() == 1);
  CHECK(ok.value().sonar.noise_fraction == 0.0);

  auto err = [](const std::string& text) { return error_of(parse_robot_toml(text, "r.toml")); };
  CHECK(err("radius_mm = 220\nmax_speed = 3\n").line == 2);
  CHECK(err("radius_mm = 220\n[actions]\nforward = { v_mm_s = 500 }\n").line == 3);
  CHECK_THAT(err("[[sonars]]\nx_mm = 500\ny_mm = 0\ntheta_deg = 0\n").message, Contains("outside the body"));
  CHECK(err("control_period_ms = 0\n").line == 1);
}

TEST_CASE("shipped worlds are found by name from any working directory", "[sim][files][search]") {
  const auto cwd = std::filesystem::current_path();
  std::filesystem::current_path(std::filesystem::temp_directory_path());
  const auto p = find_world("corridor");
  const auto by_ext = find_world("corridor.toml");
  const auto w = open_world("corridor");
  const auto missing = find_world("no-such-world");
  std::filesystem::current_path(cwd);
  REQUIRE(p.ok());
  CHECK(p.value().filename() == "corridor.toml");
  CHECK(by_ext.ok());
  REQUIRE(w.ok());
  CHECK(w.value().name == "corridor");
  REQUIRE_FALSE(missing.ok());
  CHECK_THAT(missing.error().message, Contains("searched"));
  CHECK_THAT(missing.error().message, Contains("share/rprime/worlds"));
  CHECK_THAT(missing.error().message, Contains("(there are: ") && Contains("corridor") && Contains(", lab"));
  // A path is taken as a path.
  CHECK(open_world((data_dir / "small.map").string()).ok());
  CHECK_FALSE(open_world("./nope.toml").ok());
}

TEST_CASE("RPRIME_WORLDS_PATH is searched first", "[sim][files][search]") {
  ::setenv("RPRIME_WORLDS_PATH", data_dir.c_str(), 1);
  const auto p = find_world("two_rooms");
  const auto names = list_worlds();
  ::unsetenv("RPRIME_WORLDS_PATH");
  REQUIRE(p.ok());
  CHECK(p.value().filename() == "two_rooms.toml");
  CHECK(std::find(names.begin(), names.end(), "two_rooms") != names.end());
  CHECK(std::find(names.begin(), names.end(), "corridor") != names.end());
}

TEST_CASE("every shipped world loads and has room to start", "[sim][files][shipped]") {
  const auto names = list_worlds();
  for (const char* required : {"corridor", "cluttered", "people", "validation", "lab"}) {
    CHECK(std::find(names.begin(), names.end(), required) != names.end());
  }
  for (const std::string& name : names) {
    INFO("world " << name);
    const auto w = open_world(name);
    REQUIRE(w.ok());
    CHECK(simulator::check(w.value(), robot_config{}).empty());
    simulator sim(w.value(), robot_config{}, 1);
    REQUIRE(sim.start_pose_found());
    for (int i = 0; i < 50; ++i) {
      const auto p = sim.sample_start_pose();
      REQUIRE(p.ok());
      REQUIRE(sim.set_pose(p.value().x_mm, p.value().y_mm, p.value().theta_rad) == rprime::core::status::ok);
    }
  }
}

TEST_CASE("the corridor world matches the documented layout", "[sim][files][shipped]") {
  const auto w = open_world("corridor");
  REQUIRE(w.ok());
  CHECK(w.value().bounds().max == vec2{20000, 10000});
  CHECK(w.value().boxes().size() == 8);
  CHECK(w.value().segments().size() == 20);
  CHECK(w.value().edges().size() == 52);
}
