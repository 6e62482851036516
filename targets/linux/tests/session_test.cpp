#include <sys/stat.h>

#include <catch2/catch.hpp>

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "fakes/fake_hal.hpp"
#include "rprime/core/policy_image.hpp"
#include "rprime/firmware/scripted_robot.hpp"
#include "rprime/linux/options.hpp"
#include "rprime/linux/session.hpp"
#include "rprime/psos/packet.hpp"

using namespace rprime;
using namespace rprime::linux_target;

namespace {

posix::result<options> parse(std::initializer_list<const char*> args) {
  std::vector<const char*> argv{"rprime-linux"};
  argv.insert(argv.end(), args.begin(), args.end());
  return parse_options(static_cast<int>(argv.size()), argv.data());
}

// The message parse() refuses `args` with ("" when it accepts them).
std::string refusal(std::initializer_list<const char*> args) {
  const auto r = parse(args);
  return r ? std::string() : r.error().message;
}

// Runs the session against the scripted robot until it sent `sips` SIPs,
// advancing the clock 1 ms per idle pass.
void run_for(session& s, fakes::manual_clock& clock, const firmware::scripted_robot& robot, std::uint32_t sips) {
  for (int guard = 0; robot.stats().sips < sips && guard < 200000; ++guard) {
    if (!s.run_once()) clock.advance(1);
  }
}

}  // namespace

TEST_CASE("rprime-linux options: one link, valid numbers", "[targets][linux]") {
  const auto serial = parse({"--serial", "/dev/ttyS0", "--baud", "19200", "--steps", "50", "--mode", "eval", "--save",
                             "p.rppi", "--save-every", "10"});
  REQUIRE(serial.ok());
  const options& o = serial.value();
  CHECK(o.serial == "/dev/ttyS0");
  CHECK(o.baud == 19200);
  CHECK(o.steps == 50);
  CHECK(o.mode == run_mode::eval);
  CHECK(o.save_every == 10);
  const auto can = parse({"--can", "can0"});
  REQUIRE(can.ok());
  CHECK(can.value().can == "can0");

  CHECK(refusal({}).find("exactly one robot link") != std::string::npos);
  CHECK_FALSE(refusal({"--serial", "a", "--can", "b"}).empty());
  CHECK_FALSE(refusal({"--serial", "a", "--steps", "-3"}).empty());
  CHECK_FALSE(refusal({"--serial", "a", "--steps", "12x"}).empty());
  CHECK_FALSE(refusal({"--serial", "a", "--baud", "0"}).empty());
  CHECK_FALSE(refusal({"--serial", "a", "--mode", "teach"}).empty());
  CHECK(refusal({"--serial"}) == "--serial needs a value");
  CHECK_FALSE(refusal({"--serial", "a", "--save-every", "5"}).empty());
  CHECK(refusal({"--frobnicate"}) == "unknown option '--frobnicate'");
}

TEST_CASE("rprime-linux session: one learning step per SIP over PSOS", "[targets][linux]") {
  fakes::manual_clock clock;
  firmware::scripted_robot robot{clock};
  session s{robot, clock, run_mode::learn};
  run_for(s, clock, robot, 120);
  CHECK(robot.stats().sips == 120);
  CHECK(s.link_up());
  // The scripted robot's first SIP carries 4 of the 7 discs: that cycle
  // does not drive (unread discs); every later one steps.
  CHECK(s.stats().steps + s.stats().step_failures == s.stats().cycles);
  CHECK(s.stats().step_failures == 1);
  CHECK(s.stats().steps >= 117);  // every SIP after the handshake and the first sweep
  CHECK(robot.stats().vel_commands >= s.stats().steps);
  CHECK(s.controller().counters().updates + 1 == s.stats().steps);
  CHECK(robot.rx_stats().rejected() == 0);

  REQUIRE(s.shutdown() == core::status::ok);
  CHECK(robot.commanded_v() == 0);
  CHECK(robot.commanded_omega() == 0);
  CHECK_FALSE(robot.open());  // CLOSE reached the robot
}

TEST_CASE("rprime-linux session: eval mode never updates the table", "[targets][linux]") {
  fakes::manual_clock clock;
  firmware::scripted_robot robot{clock};
  session s{robot, clock, run_mode::eval};
  const std::uint32_t crc = s.controller().table_crc();
  run_for(s, clock, robot, 60);
  CHECK(s.stats().steps >= 58);
  CHECK(s.controller().counters().updates == 0);
  CHECK(s.controller().table_crc() == crc);
}

TEST_CASE("rprime-linux policy files round-trip and reject junk", "[targets][linux]") {
  fakes::manual_clock clock;
  firmware::scripted_robot robot{clock};
  session s{robot, clock, run_mode::learn};
  run_for(s, clock, robot, 80);
  const std::string path = "linux_session_test.rppi";
  REQUIRE(save_policy(path, s.controller(), 7).ok());

  fakes::manual_clock clock2;
  firmware::scripted_robot robot2{clock2};
  session t{robot2, clock2, run_mode::learn};
  REQUIRE(load_policy(path, t.controller()).ok());
  CHECK(t.controller().table_crc() == s.controller().table_crc());
  CHECK(t.controller().rho_raw() == s.controller().rho_raw());

  std::FILE* f = std::fopen(path.c_str(), "r+b");
  REQUIRE(f != nullptr);
  std::fseek(f, 200, SEEK_SET);
  std::fputc(0x5A, f);
  std::fclose(f);
  const auto corrupt = load_policy(path, t.controller());
  REQUIRE_FALSE(corrupt.ok());
  CHECK(corrupt.error().code == core::status::corrupt);
  CHECK(corrupt.error().message.find("not a policy image") != std::string::npos);
  const auto missing = load_policy("no/such/file.rppi", t.controller());
  REQUIRE_FALSE(missing.ok());
  CHECK(missing.error().code == core::status::not_found);
  std::remove(path.c_str());
}

TEST_CASE("rprime-linux session: a robot of an unknown model is refused, not decoded as a Pioneer 1",
          "[targets][linux]") {
  fakes::manual_clock clock;
  fakes::fake_byte_stream wire;
  session s{wire, clock, run_mode::learn};
  const auto push = [&](std::uint8_t type, const std::vector<std::uint8_t>& data) {
    const auto f = psos::frame::make(type, data.data(), data.size()).value();
    wire.push(std::vector<std::uint8_t>(f.data(), f.data() + f.size()));
    for (int i = 0; i < 3; ++i) (void)s.run_once();
  };
  push(0, {});
  push(1, {});
  const std::string ident = std::string("lab") + '\0' + "Pioneer" + '\0' + "peoplebot" + '\0';
  push(2, std::vector<std::uint8_t>(ident.begin(), ident.end()));
  REQUIRE(s.refused_subclass() != nullptr);
  CHECK(std::string(s.refused_subclass()) == "peoplebot");
  CHECK_FALSE(s.link_up());
  CHECK(s.stats().steps == 0);
}

TEST_CASE("rprime-linux reads a version-2 image and refuses a FIFO at once", "[targets][linux]") {
  controller_type c;
  core::agent_config cfg;
  cfg.phi_power = 2;  // a version-2 field: the image is the larger format 2
  REQUIRE(c.configure(cfg) == core::status::ok);
  REQUIRE(core::image_version_for(cfg) == 2);
  std::vector<std::uint8_t> bytes(core::image_size_max<controller_type::encoder_type>());
  const auto n = core::save_image(c, 3, bytes.data(), bytes.size());
  REQUIRE(n.ok());
  REQUIRE(n.value() > core::image_size<controller_type::encoder_type>());
  const std::string path = "linux_session_test_v2.rppi";
  std::FILE* f = std::fopen(path.c_str(), "wb");
  REQUIRE(f != nullptr);
  REQUIRE(std::fwrite(bytes.data(), 1, n.value(), f) == n.value());
  std::fclose(f);
  controller_type d;
  const auto v2 = load_policy(path, d);
  INFO((v2 ? std::string() : v2.error().message));
  CHECK(v2.ok());  // was "truncated": only the version-1 size was read
  CHECK(d.table_crc() == c.table_crc());
  std::remove(path.c_str());

  const std::string fifo = "linux_session_test.fifo";
  std::remove(fifo.c_str());
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  const auto from_fifo = load_policy(fifo, d);  // used to block in open(2)
  REQUIRE_FALSE(from_fifo.ok());
  CHECK(from_fifo.error().code == core::status::invalid_argument);
  CHECK(from_fifo.error().message.find("not a regular file") != std::string::npos);
  std::remove(fifo.c_str());
}

TEST_CASE("rprime-linux saves crash-safe: temporaries of dead processes go, a failed save leaves none",
          "[targets][linux]") {
  namespace fs = std::filesystem;
  controller_type c;
  const fs::path dir = "linux_session_test_save";
  fs::remove_all(dir);
  fs::create_directory(dir);
  const std::string path = (dir / "table.rppi").string();
  // What a save killed between creating its temporary file and the rename
  // leaves behind: pid 999999 is above the kernel's pid_max, so not alive.
  const fs::path stale = path + ".tmp.999999.0";
  std::FILE* f = std::fopen(stale.c_str(), "wb");
  REQUIRE(f != nullptr);
  std::fputs("half a table", f);
  std::fclose(f);
  const auto saved = save_policy(path, c, 1);
  INFO((saved ? std::string() : saved.error().message));
  REQUIRE(saved.ok());
  CHECK_FALSE(fs::exists(stale));
  std::size_t entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++entries;
  CHECK(entries == 1);  // the table only

  // A save that cannot rename (the target is a directory) keeps the old
  // state and leaves no temporary behind.
  const std::string blocked = (dir / "sub").string();
  fs::create_directory(blocked);
  const auto refused = save_policy(blocked, c, 2);
  REQUIRE_FALSE(refused.ok());
  CHECK(refused.error().code == core::status::io_error);
  CHECK(refused.error().message.find(blocked) != std::string::npos);
  CHECK(fs::is_directory(blocked));
  entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++entries;
  CHECK(entries == 2);  // the table and the directory
  fs::remove_all(dir);
}
