// hal/can/rprime.dbc and the C++ message tables are one truth: the checked-in
// file must be exactly what the tables generate, and (read back with a small
// independent parser) describe the same frames the codec produces.
#include <catch2/catch.hpp>

#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "rprime/can/dbc.hpp"
#include "rprime/can/messages.hpp"

using namespace rprime;
using namespace rprime::can;

namespace {

std::string read_file(const char* path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

struct dbc_signal {
  int start = 0, length = 0;
  bool is_signed = false;
  double factor = 0, min = 0, max = 0;
};
struct dbc_message {
  unsigned id = 0;
  int dlc = 0;
  std::string name, sender;
  std::map<std::string, dbc_signal> signals;
};

// Parses BO_/SG_ lines (Intel byte order only: rprime uses no other).
std::map<unsigned, dbc_message> parse(const std::string& text) {
  std::map<unsigned, dbc_message> out;
  std::istringstream in(text);
  std::string line;
  dbc_message* cur = nullptr;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::string tag;
    ls >> tag;
    if (tag == "BO_") {
      dbc_message m;
      std::string name;
      char colon = 0;
      ls >> m.id >> name >> m.dlc >> m.sender;
      if (!name.empty() && name.back() == ':') name.pop_back();
      (void)colon;
      m.name = name;
      cur = &(out[m.id] = m);
    } else if (tag == "SG_" && cur != nullptr) {
      std::string name, colon, layout, scale, range;
      ls >> name >> colon >> layout >> scale >> range;
      dbc_signal s;
      char sign = 0, order = 0;
      std::sscanf(layout.c_str(), "%d|%d@%c%c", &s.start, &s.length, &order, &sign);
      REQUIRE(order == '1');
      s.is_signed = sign == '-';
      double offset = 1;
      std::sscanf(scale.c_str(), "(%lf,%lf)", &s.factor, &offset);
      REQUIRE(offset == 0);
      std::sscanf(range.c_str(), "[%lf|%lf]", &s.min, &s.max);
      cur->signals[name] = s;
    } else if (!tag.empty()) {
      cur = nullptr;
    }
  }
  return out;
}

// A signal read the DBC way: little-endian bits from start, scaled.
double dbc_value(const hal::can_frame& f, const dbc_signal& s) {
  std::uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v |= std::uint64_t{f.data[i]} << (8 * i);
  std::int64_t raw = static_cast<std::int64_t>((v >> s.start) & ((std::uint64_t{1} << s.length) - 1));
  if (s.is_signed && (raw >> (s.length - 1)) != 0) raw -= std::int64_t{1} << s.length;
  return static_cast<double>(raw) * s.factor;
}

}  // namespace

TEST_CASE("hal/can/rprime.dbc is exactly what the message tables generate") {
  const std::string file = read_file(RPRIME_CAN_DBC_FILE);
  REQUIRE_FALSE(file.empty());
  INFO("regenerate with: rprime-can-dbc " RPRIME_CAN_DBC_FILE);
  CHECK(file == render_dbc());
}

TEST_CASE("the DBC, read back, describes every message and signal of the tables") {
  const auto dbc = parse(read_file(RPRIME_CAN_DBC_FILE));
  REQUIRE(dbc.size() == message_count);
  for (const message_def& m : messages) {
    INFO(m.name);
    REQUIRE(dbc.count(m.id) == 1);
    const dbc_message& d = dbc.at(m.id);
    CHECK(d.name == m.name);
    CHECK(d.dlc == m.dlc);
    CHECK(d.sender == to_string(m.sender));
    REQUIRE(d.signals.size() == m.signal_count);
    for (std::size_t i = 0; i < m.signal_count; ++i) {
      const signal_def& s = m.signals[i];
      INFO(s.name);
      REQUIRE(d.signals.count(s.name) == 1);
      const dbc_signal& g = d.signals.at(s.name);
      CHECK(g.start == s.start_bit);
      CHECK(g.length == s.length);
      CHECK(g.is_signed == s.is_signed);
      CHECK(g.factor == Approx(double(s.factor_num) / s.factor_den));
      CHECK(g.min == Approx(double(s.raw_min) * s.factor_num / s.factor_den));
      CHECK(g.max == Approx(double(s.raw_max) * s.factor_num / s.factor_den));
    }
  }
}

TEST_CASE("frames from the C++ encoders decode per the DBC to the values encoded") {
  const auto dbc = parse(read_file(RPRIME_CAN_DBC_FILE));
  const hal::can_frame m = encode(velocity_command(-123, -45, 200)).value();
  const auto& ms = dbc.at(m.id).signals;
  CHECK(dbc_value(m, ms.at("v")) == -123);
  CHECK(dbc_value(m, ms.at("omega")) == Approx(-45.0));
  CHECK(dbc_value(m, ms.at("cycle")) == 200);
  CHECK(dbc_value(m, ms.at("action")) == 255);

  sonar_msg s;
  s.part = 1;
  s.cycle = 77;
  s.valid_bits = 0b011;
  s.range_mm[0] = 4321;
  s.range_mm[1] = 200;
  s.range_mm[2] = 65535;
  const hal::can_frame f = encode(s).value();
  const auto& ss = dbc.at(f.id).signals;
  CHECK(dbc.at(f.id).name == "sonar_b");
  CHECK(dbc_value(f, ss.at("cycle")) == 77);
  CHECK(dbc_value(f, ss.at("range3")) == 4321);
  CHECK(dbc_value(f, ss.at("range4")) == 200);
  CHECK(dbc_value(f, ss.at("range5")) == 65535);
  CHECK(dbc_value(f, ss.at("valid3")) == 1);
  CHECK(dbc_value(f, ss.at("valid5")) == 0);
}
