#include "rprime/core/status.hpp"
#include "rprime/posix/tcp.hpp"
#include "rprime/view/server.hpp"

namespace rprime::view {

posix::result<void> parse_view_address(const std::string& spec, const std::string& bind, server_config& out) {
  posix::endpoint ep;
  if (posix::parse_endpoint(spec, ep, bind.empty() ? "127.0.0.1" : bind, true) != core::status::ok) {
    return posix::error{"--view '" + spec + "': want [HOST:]PORT, port 0..65535 (0 = any free port)"};
  }
  if (!bind.empty() && ep.host != bind) {
    return posix::error{"--view " + spec + " names host '" + ep.host + "' but --bind is '" + bind +
                        "': give the host once"};
  }
  if (bind.empty() && !posix::is_loopback(ep)) {
    return posix::error{"--view " + spec +
                        " would listen beyond this machine (not a loopback address); to allow it, say so: --bind " +
                        ep.host + " --view " + std::to_string(ep.port)};
  }
  out.host = ep.host;
  out.port = ep.port;
  out.remote = !bind.empty();
  return {};
}

}  // namespace rprime::view
