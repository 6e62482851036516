// rprime/version.hpp is generated from project(VERSION) and agrees with it.
#include <catch2/catch.hpp>
#include <cstring>

#include "rprime/version.hpp"

TEST_CASE("version.hpp carries the project version", "[lib][version]") {
  CHECK(std::strcmp(RPRIME_VERSION_STRING, RPRIME_TEST_PROJECT_VERSION) == 0);
  CHECK(RPRIME_VERSION_MAJOR == RPRIME_TEST_PROJECT_VERSION_MAJOR);
  CHECK(RPRIME_VERSION_MINOR == RPRIME_TEST_PROJECT_VERSION_MINOR);
  CHECK(RPRIME_VERSION_PATCH == RPRIME_TEST_PROJECT_VERSION_PATCH);
  CHECK(RPRIME_VERSION_NUMBER == RPRIME_VERSION_MAJOR * 10000 + RPRIME_VERSION_MINOR * 100 + RPRIME_VERSION_PATCH);
  static_assert(rprime::version.major == RPRIME_VERSION_MAJOR);
  CHECK(rprime::version.minor == RPRIME_VERSION_MINOR);
  CHECK(rprime::version.patch == RPRIME_VERSION_PATCH);
  CHECK(std::strcmp(rprime::version.text, RPRIME_VERSION_STRING) == 0);
}
