// What the view's server accepts, as a pure function of the request target
// (tested without a socket). The server serves a fixed list of names; this
// screens everything before routing.
#pragma once

#include <cstddef>
#include <string_view>

namespace rprime::view {

// Longest request target (path + query) the server reads, characters.
inline constexpr std::size_t max_target_chars = 1024;

// The verdict on a request target.
enum class target_verdict : unsigned char {
  ok,           // route it (an unknown name still gets 404 from routing)
  not_found,    // 404: "..", a backslash, a NUL or a non-absolute path
  bad_request,  // 400: longer than max_target_chars
};

// Screens `target` (the raw request target) and `path` (its decoded path).
target_verdict check_target(std::string_view target, std::string_view path);

}  // namespace rprime::view
