// A careless user's inputs: FIFOs, worlds the robot cannot fit, outputs
// that cannot be written or that overwrite each other, tables no
// controller accepts, and misleading flags. Each gets a clear error and a
// non-zero exit before anything runs, and nothing is lost.
#include <sys/stat.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

#include "cli_test_support.hpp"
#include "rprime/core/crc32.hpp"

using cli_test::run_rprime;
using cli_test::temp_dir;

namespace {

void write(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  f << text;
}

// Expects exit `code` and `want` in stderr.
void expect(const cli_test::outcome& o, int code, const std::string& want) {
  INFO(o.out << o.err);
  CHECK(o.code == code);
  CHECK(o.err.find(want) != std::string::npos);
}

// A trained table in `dir`/t.rpt.
std::string trained(const temp_dir& d) {
  const auto o = run_rprime({"train", "--teacher-steps", "50", "--steps", "50", "--no-plot", "--out", d / "t"});
  REQUIRE(o.code == 0);
  return d / "t/table.rpt";
}

std::uint32_t le32(const std::vector<std::uint8_t>& b, std::size_t off) {
  return static_cast<std::uint32_t>(b[off]) | static_cast<std::uint32_t>(b[off + 1]) << 8 |
         static_cast<std::uint32_t>(b[off + 2]) << 16 | static_cast<std::uint32_t>(b[off + 3]) << 24;
}

// `table` with the 32-bit field at `off` replaced by `v` and the CRC made
// right again: intact bytes, impossible values.
std::string patched(const temp_dir& d, const std::string& table, std::size_t off, std::uint32_t v,
                    const std::string& name) {
  const std::string text = cli_test::slurp(table);
  std::vector<std::uint8_t> b(text.begin(), text.end());
  for (int i = 0; i < 4; ++i) b[off + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(v >> (8 * i));
  const std::size_t total = le32(b, 8);
  const std::uint32_t crc = rprime::core::crc32(b.data(), total - 4);
  for (int i = 0; i < 4; ++i) b[total - 4 + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(crc >> (8 * i));
  const std::string path = d / name;
  write(path, std::string(b.begin(), b.end()));
  return path;
}

}  // namespace

TEST_CASE("a FIFO as a policy image is refused at once by every reader") {
  temp_dir d;
  const std::string fifo = d / "p.rpt";
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  // Each of these blocked for ever in open(2).
  expect(run_rprime({"inspect", fifo}), 2, "not a regular file");
  expect(run_rprime({"eval", fifo}), 2, "not a regular file");
  expect(run_rprime({"run", "--table", fifo, "--steps", "5"}), 2, "not a regular file");
  expect(run_rprime({"train", "--resume", fifo, "--out", d / "o", "--no-plot"}), 2, "not a regular file");
  expect(run_rprime({"export-table", fifo, d / "slot.bin"}), 2, "not a regular file");
}

TEST_CASE("a world the robot fits nowhere, or whose home is not free, is refused by name") {
  temp_dir d;
  // A 400 x 400 mm room with a box in it, a 400 mm corridor, zero-size bounds.
  write(d / "room.toml", "name = \"room\"\n[[wall]]\npoints = [[0, 0], [400, 0], [400, 400], [0, 400]]\n"
                         "closed = true\n[[box]]\nmin = [150, 150]\nmax = [250, 250]\n");
  write(d / "corridor.toml", "name = \"slot\"\n[[wall]]\npoints = [[0, 0], [10000, 0]]\n"
                             "[[wall]]\npoints = [[0, 400], [10000, 400]]\n");
  for (const char* w : {"room.toml", "corridor.toml"}) {
    expect(run_rprime({"train", "--world", d / w, "--steps", "10", "--teacher-steps", "0", "--no-plot", "--out",
                       d / "o"}),
           2, "no free start pose with 220 mm clearance");
  }
  // Home inside a box, and 90 km away.
  const std::string room = "[[wall]]\npoints = [[0, 0], [5000, 0], [5000, 5000], [0, 5000]]\nclosed = true\n";
  write(d / "boxed.toml", "name = \"boxed\"\nhome = [2000, 2000]\n" + room +
                              "[[box]]\nmin = [1500, 1500]\nmax = [2500, 2500]\n");
  write(d / "far.toml", "name = \"far\"\nhome = [90000000, 0]\n" + room);
  for (const char* w : {"boxed.toml", "far.toml"}) {
    expect(run_rprime({"train", "--world", d / w, "--steps", "10", "--teacher-steps", "0", "--no-plot", "--out",
                       d / "o"}),
           2, "is not a free place for robot");
  }
  const std::string table = trained(d);
  expect(run_rprime({"eval", table, "--world", d / "room.toml", "--episodes", "1", "--steps", "10"}), 1,
         "no free start pose");
}

TEST_CASE("an output that cannot be written is found before the run, not after it") {
  temp_dir d;
  REQUIRE(::mkdir((d / "dir").c_str(), 0755) == 0);
  // A directory as --save: refused before any step (it used to train, then lose the table).
  const auto o = run_rprime({"train", "--save", d / "dir", "--teacher-steps", "20", "--steps", "20", "--no-plot",
                             "--out", d / "o"});
  expect(o, 2, "--save: cannot write '" + (d / "dir") + "': it is a directory");
  CHECK(o.out.find("teacher phase") == std::string::npos);
  expect(run_rprime({"run", "--learn", "--save", d / "dir", "--steps", "20"}), 2, "it is a directory");
  expect(run_rprime({"train", "--save", d / "no/such/dir/t.rpt", "--steps", "20", "--no-plot", "--out", d / "o"}), 2,
         "--save: cannot write");
}

TEST_CASE("a --log that fails to write exits non-zero, and the table is still saved") {
  temp_dir d;
  const auto o = run_rprime({"train", "--log", "/dev/full", "--teacher-steps", "20", "--steps", "20", "--no-plot",
                             "--out", d / "o"});
  INFO(o.out << o.err);
  CHECK(o.code == 1);
  CHECK(o.err.find("/dev/full") != std::string::npos);
  CHECK(cli_test::exists(d / "o/table.rpt"));
  const auto r = run_rprime({"run", "--learn", "--log", "/dev/full", "--save", d / "r.rpt", "--steps", "20"});
  INFO(r.out << r.err);
  CHECK(r.code == 1);
  CHECK(cli_test::exists(d / "r.rpt"));
}

TEST_CASE("outputs that would overwrite each other or an input are refused") {
  temp_dir d;
  const std::string table = trained(d);
  const std::string before = cli_test::slurp(table);
  expect(run_rprime({"export-table", table, table}), 2, "is the POLICY input");
  CHECK(cli_test::slurp(table) == before);
  expect(run_rprime({"train", "--log", d / "F", "--save", d / "F", "--steps", "10", "--no-plot", "--out", d / "o"}),
         2, "name the same file");
  expect(run_rprime({"train", "--log", d / "./F", "--save", d / "F", "--steps", "10", "--no-plot", "--out", d / "o"}),
         2, "name the same file");
  expect(run_rprime({"run", "--table", table, "--log", table, "--steps", "10"}), 2, "is the --table input");
  CHECK(cli_test::slurp(table) == before);
  expect(run_rprime({"train", "--resume", table, "--save", table, "--log", table, "--steps", "10", "--no-plot",
                     "--out", d / "o"}),
         2, "--log");
  CHECK(cli_test::slurp(table) == before);
  // Training on in place stays allowed: the table is read whole before the run.
  const auto again = run_rprime({"train", "--resume", table, "--save", table, "--steps", "10", "--no-plot", "--out", d / "o"});
  INFO(again.out << again.err);
  CHECK(again.code == 0);
}

TEST_CASE("a table no controller accepts is refused by every reader, naming the field") {
  temp_dir d;
  const std::string table = trained(d);
  // Header: ... 21 algo, 22 phi, 23 rho fraction bits, 24 alpha (q30), 28 beta, 32 epsilon.
  const std::string alpha0 = patched(d, table, 24, 0, "alpha0.rpt");
  const std::string eps2 = patched(d, table, 32, 2u << 30, "eps.rpt");
  for (const auto& [path, field] : {std::pair{alpha0, "alpha"}, std::pair{eps2, "epsilon"}}) {
    expect(run_rprime({"inspect", path}), 2, field);
    expect(run_rprime({"export-table", path, d / "slot.bin"}), 2, field);
    expect(run_rprime({"train", "--resume", path, "--steps", "10", "--no-plot", "--out", d / "o"}), 2, field);
    const auto r = run_rprime({"run", "--table", path, "--steps", "10"});
    expect(r, 2, path);
    CHECK(r.err.find(field) != std::string::npos);
    expect(run_rprime({"eval", path, "--episodes", "1", "--steps", "10"}), 2, field);
  }
  CHECK_FALSE(cli_test::exists(d / "slot.bin"));
}

TEST_CASE("flags that used to mislead get a clear word") {
  temp_dir d;
  expect(run_rprime({"train", "--seed", "-1", "--steps", "10", "--out", d / "o"}), 2, "non-negative");
  const auto baud = run_rprime({"run", "--serial", "/dev/null", "--baud", "0"});
  expect(baud, 2, "4000000");
  CHECK(baud.err.size() < 400);
  expect(run_rprime({"train", "--band-scale", "1e300", "--steps", "10", "--out", d / "o"}), 2, "--band-scale");
  for (const char* flag : {"--world", "--noise"}) {
    expect(run_rprime({"run", "--serial", "/no/such/tty", flag, std::string(flag) == "--world" ? "lab" : "0.1"}), 2,
           "do nothing with --serial");
  }
  expect(run_rprime({"run", "--can", "vcan9", "--give-up", "0"}), 2, "--give-up");
}
