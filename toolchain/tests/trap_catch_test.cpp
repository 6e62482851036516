// A Catch2 binary with one failing and one passing case, run by hand (not
// discovered): a failed CHECK on the target must fail ctest.
#include <catch2/catch.hpp>

TEST_CASE("a deliberately failing case", "[trap]") {
  const int two = 2;
  CHECK(two + two == 5);
}

TEST_CASE("a passing case with spaces", "[trap]") {
  CHECK(2 + 2 == 4);
}
