// rprime export-table: a trained table becomes a firmware flash slot.
#include <catch2/catch.hpp>

#include "cli_test_support.hpp"
#include "rprime/core/policy_image.hpp"
#include "rprime/core/turn_encoder.hpp"
#include "rprime/host/export_table.hpp"
#include "rprime/store/policy_store.hpp"

using cli_test::run_rprime;
using cli_test::slurp;
using cli_test::temp_dir;

namespace {

std::vector<std::uint8_t> bytes_of(const std::string& path) {
  const std::string s = slurp(path);
  return {s.begin(), s.end()};
}

}  // namespace

TEST_CASE("export-table writes a slot the firmware's loader accepts, with the generation stamped") {
  temp_dir d;
  REQUIRE(run_rprime({"train", "--paper", "--teacher-steps", "200", "--steps", "300", "--seed", "3", "--no-plot", "--out",
                      d.path, "--save", d / "t.rpt"})
              .code == 0);
  const auto r = run_rprime({"export-table", d / "t.rpt", d / "slot.bin", "--generation", "100"});
  INFO(r.err);
  REQUIRE(r.code == 0);
  CHECK(r.out.find("generation 100") != std::string::npos);

  // The default slot is the firmware's (store::slot_bytes, which sizes its NOR slots).
  const auto slot = bytes_of(d / "slot.bin");
  REQUIRE(slot.size() == rprime::store::slot_bytes<rprime::core::three_signal_encoder>);
  REQUIRE(slot.size() == 1280);
  CHECK(r.out.find("1280 bytes") != std::string::npos);
  constexpr std::size_t image = rprime::core::image_size<rprime::core::three_signal_encoder>();
  for (std::size_t i = image; i < slot.size(); ++i) REQUIRE(slot[i] == 0xFF);  // erased NOR past the image

  const auto info = rprime::core::inspect_image<rprime::core::three_signal_encoder>(slot.data(), slot.size());
  REQUIRE(info.ok());
  CHECK(info.value().generation == 100);

  // The table itself is unchanged: only the generation and the CRC differ.
  const auto original = bytes_of(d / "t.rpt");
  REQUIRE(original.size() == image);
  CHECK(std::equal(original.begin() + 16, original.end() - 4, slot.begin() + 16));

  const std::string c = slurp(d / "slot.bin.c");
  CHECK(c.find("const uint8_t rprime_policy_slot[1280] = {") != std::string::npos);
  CHECK(c.find("0x52, 0x50, 0x50, 0x49,") != std::string::npos);  // magic "RPPI", little-endian
}

TEST_CASE("export-table writes the recommended learner's table into the roaming firmware's slot") {
  temp_dir d;
  REQUIRE(run_rprime({"train", "--teacher-steps", "100", "--steps", "100", "--seed", "4", "--no-plot", "--out", d.path,
                      "--save", d / "t.rpt"})
              .code == 0);
  const auto r = run_rprime({"export-table", d / "t.rpt", d / "slot.bin", "--generation", "5"});
  INFO(r.err);
  REQUIRE(r.code == 0);
  const auto slot = bytes_of(d / "slot.bin");
  REQUIRE(slot.size() == rprime::store::slot_bytes<rprime::core::turn_memory_encoder>);
  REQUIRE(slot.size() == 3328);
  const auto info = rprime::core::inspect_image<rprime::core::turn_memory_encoder>(slot.data(), slot.size());
  REQUIRE(info.ok());
  CHECK(info.value().generation == 5);
  CHECK(info.value().state_count == 195);
  if (std::system("/usr/bin/python3 -c 'import zlib' >/dev/null 2>&1") == 0) {
    const std::string py = std::string("/usr/bin/python3 ") + RPRIME_SOURCE_DIR + "/tools/export-table '" +
                           (d / "t.rpt") + "' '" + (d / "py.bin") + "' --generation 5 >/dev/null";
    REQUIRE(std::system(py.c_str()) == 0);
    CHECK(bytes_of(d / "py.bin") == slot);
  }
}

TEST_CASE("export-table refuses a table no firmware image runs") {
  temp_dir d;
  REQUIRE(run_rprime({"train", "--paper", "--encoder", "seven", "--teacher-steps", "20", "--steps", "20", "--no-plot",
                      "--out", d.path, "--save", d / "t.rpt"})
              .code == 0);
  const auto r = run_rprime({"export-table", d / "t.rpt", d / "slot.bin"});
  CHECK(r.code == 2);
  CHECK(r.err.find("the firmware runs") != std::string::npos);
  CHECK_FALSE(cli_test::exists(d / "slot.bin"));
}

TEST_CASE("export-table matches the firmware tree's tools/export-table byte for byte") {
  if (std::system("/usr/bin/python3 -c 'import zlib' >/dev/null 2>&1") != 0) {
    WARN("no /usr/bin/python3: cross-check against tools/export-table not run");
    return;
  }
  // The paper's table is a version-1 image, a variant's (phi^2) a version-2 one: the firmware's slots hold either.
  const std::string phi_power = GENERATE("1", "2");
  temp_dir d;
  REQUIRE(run_rprime({"train", "--paper", "--teacher-steps", "100", "--steps", "100", "--seed", "5", "--phi-power", phi_power,
                      "--no-plot", "--out", d.path, "--save", d / "t.rpt"})
              .code == 0);
  REQUIRE(run_rprime({"export-table", d / "t.rpt", d / "cpp.bin", "--generation", "7"}).code == 0);
  const std::string py = std::string("/usr/bin/python3 ") + RPRIME_SOURCE_DIR + "/tools/export-table '" +
                         (d / "t.rpt") + "' '" + (d / "py.bin") + "' --generation 7 >/dev/null";
  REQUIRE(std::system(py.c_str()) == 0);
  CHECK(bytes_of(d / "cpp.bin") == bytes_of(d / "py.bin"));
}

TEST_CASE("export-table refuses damaged tables and slots too small, naming the file") {
  temp_dir d;
  REQUIRE(run_rprime({"train", "--paper", "--teacher-steps", "50", "--steps", "50", "--no-plot", "--out", d.path, "--save",
                      d / "t.rpt"})
              .code == 0);
  std::string bytes = slurp(d / "t.rpt");
  bytes[200] = static_cast<char>(bytes[200] ^ 0x10);
  {
    std::ofstream(d / "bad.rpt", std::ios::binary) << bytes;
  }
  auto r = run_rprime({"export-table", d / "bad.rpt", d / "slot.bin"});
  CHECK(r.code == 2);
  CHECK(r.err.find("bad.rpt") != std::string::npos);
  CHECK(r.err.find("corrupt") != std::string::npos);
  CHECK_FALSE(cli_test::exists(d / "slot.bin"));

  r = run_rprime({"export-table", d / "t.rpt", d / "slot.bin", "--slot-size", "1024"});
  CHECK(r.code == 2);
  CHECK(r.err.find("does not fit a 1024-byte slot") != std::string::npos);
}
