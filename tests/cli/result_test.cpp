// posix::result<T, E>: a value or an error with a printable message.
#include "rprime/posix/result.hpp"

#include <catch2/catch.hpp>
#include <memory>
#include <string>
#include <type_traits>

#include "rprime/posix/files.hpp"

namespace {

using rprime::posix::error;
using rprime::posix::file_error;
using rprime::posix::file_fault;
using rprime::posix::result;

result<int> half(int n) {
  if (n % 2 != 0) return error{std::to_string(n) + " is odd"};
  return n / 2;
}

result<void, file_error> missing() {
  return file_error{{"cannot open 'x': No such file or directory"}, file_fault::not_found};
}

}  // namespace

TEST_CASE("result holds a value or an error, never both") {
  const auto h = half(8);
  REQUIRE(h.ok());
  CHECK(static_cast<bool>(h));
  CHECK(h.value() == 4);
  CHECK_THROWS(h.error());

  const auto odd = half(7);
  REQUIRE_FALSE(odd.ok());
  CHECK_FALSE(static_cast<bool>(odd));
  CHECK(odd.error().message == "7 is odd");
  CHECK_THROWS(odd.value());
}

TEST_CASE("result moves a value out that cannot be copied") {
  result<std::unique_ptr<int>> r = std::make_unique<int>(3);
  REQUIRE(r.ok());
  const std::unique_ptr<int> p = std::move(r).value();
  CHECK(*p == 3);
}

TEST_CASE("result<void> is success by default, and an error keeps its detail until passed on") {
  const result<void> fine;
  CHECK(fine.ok());
  CHECK_THROWS(fine.error());

  const auto m = missing();
  REQUIRE_FALSE(m.ok());
  CHECK(m.error().fault == file_fault::not_found);
  const result<void> passed = m;  // a file_error passed on as a plain error keeps its message
  REQUIRE_FALSE(passed.ok());
  CHECK(passed.error().message == "cannot open 'x': No such file or directory");

  const result<int, file_error> read = file_error{{"too large"}, file_fault::too_large};
  const result<int> as_error = read;
  CHECK(as_error.error().message == "too large");
  const result<int, file_error> ok_read = 5;
  const result<int> ok_value = ok_read;
  CHECK(ok_value.value() == 5);
}

TEST_CASE("result cannot hold an error type without a message") {
  STATIC_REQUIRE(rprime::posix::error_type<error>);
  STATIC_REQUIRE(rprime::posix::error_type<file_error>);
  STATIC_REQUIRE_FALSE(rprime::posix::error_type<int>);
  STATIC_REQUIRE_FALSE(std::is_convertible_v<result<void>, result<void, file_error>>);  // no silent widening
}
