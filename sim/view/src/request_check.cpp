#include "rprime/view/request_check.hpp"

namespace rprime::view {

target_verdict check_target(std::string_view target, std::string_view path) {
  if (target.size() > max_target_chars || path.size() > max_target_chars) return target_verdict::bad_request;
  if (path.empty() || path.front() != '/') return target_verdict::not_found;
  if (path.find("..") != std::string_view::npos || target.find("..") != std::string_view::npos) {
    return target_verdict::not_found;
  }
  for (const char c : path) {
    if (c == '\\' || c == '\0') return target_verdict::not_found;
  }
  return target_verdict::ok;
}

}  // namespace rprime::view
