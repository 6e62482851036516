#include <catch2/catch.hpp>

#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "rprime/core/crc32.hpp"
#include "rprime/host/policy_file.hpp"

using rprime::experiment::runtime_controller;
using rprime::host::load_policy;
using rprime::host::save_policy;

namespace {

struct temp_dir {
  std::string path;
  temp_dir() {
    char tmpl[] = "/tmp/rprime_policy_test_XXXXXX";
    REQUIRE(::mkdtemp(tmpl) != nullptr);
    path = tmpl;
  }
  ~temp_dir() { std::system(("rm -rf '" + path + "'").c_str()); }
  temp_dir(const temp_dir&) = delete;  // would remove the directory twice
  temp_dir& operator=(const temp_dir&) = delete;
};

std::vector<std::uint8_t> slurp(const std::string& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), {}};
}
void spit(const std::string& p, const std::vector<std::uint8_t>& b) {
  std::ofstream f(p, std::ios::binary | std::ios::trunc);
  f.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}

// A controller with a non-trivial table.
void train_a_little(runtime_controller& c) {
  rprime::core::observation o;
  o.valid_mask = 0x7F;
  for (int i = 0; i < 200; ++i) {
    for (auto& r : o.range_mm) r = static_cast<std::uint16_t>(300 + (i * 37) % 3000);
    o.bump = i % 17 == 0;
    (void)c.learn_step(o);
  }
}

void reseal(std::vector<std::uint8_t>& b) {
  const std::uint32_t crc = rprime::core::crc32(b.data(), b.size() - 4);
  for (int i = 0; i < 4; ++i) b[b.size() - 4 + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(crc >> (8 * i));
}

}  // namespace

TEST_CASE("a saved table loads back bit for bit") {
  temp_dir d;
  auto a = std::make_unique<runtime_controller>();
  train_a_little(*a);
  const std::string file = d.path + "/t.rpt";
  REQUIRE(save_policy(file, *a).ok());
  auto b = std::make_unique<runtime_controller>();
  rprime::core::image_info info;
  const auto s = load_policy(file, *b, &info);
  REQUIRE(s.ok());
  CHECK(b->table_crc() == a->table_crc());
  CHECK(b->rho_raw().raw == a->rho_raw().raw);
  CHECK(info.state_count == a->state_count());
}

TEST_CASE("corrupt or foreign files are refused by name, and the controller is untouched") {
  temp_dir d;
  auto a = std::make_unique<runtime_controller>();
  train_a_little(*a);
  const std::string good = d.path + "/good.rpt";
  REQUIRE(save_policy(good, *a).ok());
  const auto bytes = slurp(good);
  auto fresh = std::make_unique<runtime_controller>();
  const std::uint32_t untouched = fresh->table_crc();

  auto refused = [&](const std::vector<std::uint8_t>& b, const std::string& want) {
    const std::string f = d.path + "/bad.rpt";
    spit(f, b);
    const auto s = load_policy(f, *fresh);
    CHECK_FALSE(s.ok());
    CHECK(s.error().message.find(f) != std::string::npos);
    CHECK(s.error().message.find(want) != std::string::npos);
    CHECK(fresh->table_crc() == untouched);
  };
  SECTION("truncated") { refused({bytes.begin(), bytes.begin() + 500}, "truncated"); }
  SECTION("not an image at all") { refused(std::vector<std::uint8_t>(2000, 'x'), "not an rprime policy image"); }
  SECTION("a flipped bit") {
    auto b = bytes;
    b[200] ^= 0x10;
    refused(b, "CRC");
  }
  SECTION("made for the seven-signal encoder") {
    auto b = bytes;
    b[16] = 2;
    reseal(b);
    refused(b, "encoder id 2");
  }
  SECTION("a future format version") {
    auto b = bytes;
    b[4] = 9;
    reseal(b);
    refused(b, "format version 9");
  }
  SECTION("empty") { refused({}, "not an rprime policy image"); }
}

TEST_CASE("a missing table file is reported by name") {
  auto c = std::make_unique<runtime_controller>();
  const auto s = load_policy("/nonexistent/dir/t.rpt", *c);
  CHECK_FALSE(s.ok());
  CHECK(s.error().message.find("/nonexistent/dir/t.rpt") != std::string::npos);
}
