// Request screening: only plain absolute paths reach routing.
#include <catch2/catch.hpp>

#include <string>

#include "rprime/view/request_check.hpp"

using rprime::view::check_target;
using rprime::view::max_target_chars;
using rprime::view::target_verdict;

TEST_CASE("plain paths are routed") {
  CHECK(check_target("/", "/") == target_verdict::ok);
  CHECK(check_target("/view.js", "/view.js") == target_verdict::ok);
  CHECK(check_target("/events?x=1", "/events") == target_verdict::ok);
  CHECK(check_target("/a.b/c", "/a.b/c") == target_verdict::ok);
}

TEST_CASE("dot-dot, backslashes and NULs are not found") {
  CHECK(check_target("/../etc/passwd", "/../etc/passwd") == target_verdict::not_found);
  CHECK(check_target("/%2e%2e/etc/passwd", "/../etc/passwd") == target_verdict::not_found);
  CHECK(check_target("/x/..", "/x/..") == target_verdict::not_found);
  CHECK(check_target("/a\\b", "/a\\b") == target_verdict::not_found);
  CHECK(check_target("/a%00b", std::string("/a\0b", 4)) == target_verdict::not_found);
  CHECK(check_target("index.html", "index.html") == target_verdict::not_found);
  CHECK(check_target("", "") == target_verdict::not_found);
}

TEST_CASE("an oversized target is a bad request") {
  const std::string at_limit = "/" + std::string(max_target_chars - 1, 'a');
  const std::string over = "/" + std::string(max_target_chars, 'a');
  CHECK(check_target(at_limit, at_limit) == target_verdict::ok);
  CHECK(check_target(over, over) == target_verdict::bad_request);
  CHECK(check_target(over + "/../x", over + "/../x") == target_verdict::bad_request);
}
