#include <catch2/catch.hpp>

#include <charconv>
#include <cmath>
#include <sstream>

#include "rprime/experiment/csv.hpp"

using rprime::experiment::csv_escape;
using rprime::experiment::csv_writer;
using rprime::experiment::format_double;

TEST_CASE("csv_escape quotes only fields that need it") {
  CHECK(csv_escape("plain") == "plain");
  CHECK(csv_escape("a,b") == "\"a,b\"");
  CHECK(csv_escape("say \"hi\"") == "\"say \"\"hi\"\"\"");
  CHECK(csv_escape("two\nlines") == "\"two\nlines\"");
  CHECK(csv_escape("") == "");
}

TEST_CASE("format_double round-trips and names non-finite values") {
  for (double v : {0.1, 1.0 / 3.0, -2.5e-9, 12345678.0, 0.0}) {
    const std::string s = format_double(v);
    double back = 0.0;
    std::from_chars(s.data(), s.data() + s.size(), back);
    CHECK(back == v);
  }
  CHECK(format_double(0.5) == "0.5");
  CHECK(format_double(std::nan("")) == "nan");
  CHECK(format_double(-INFINITY) == "-inf");
}

TEST_CASE("csv_writer writes a header and typed rows") {
  std::ostringstream out;
  csv_writer w(out);
  w.header({"seed", "arm", "rho", "ok"});
  w.field(7).field("r,prime").field(0.25).field(true).end_row();
  w.field(std::uint64_t{18446744073709551615u}).field("r").field(-1.0).field(false).end_row();
  CHECK(out.str() == "seed,arm,rho,ok\n7,\"r,prime\",0.25,1\n18446744073709551615,r,-1,0\n");
  CHECK(w.rows() == 3);
}
