#include "rprime/core/status.hpp"
#include "rprime/posix/tcp.hpp"
#include "rprime/view/server.hpp"

namespace rprime::view {

bool parse_view_address(const std::string& spec, const std::string& bind, server_config& out, std::string& error) {
  posix::endpoint ep;
  if (posix::parse_endpoint(spec, ep, bind.empty() ? "127.0.0.1" : bind, true) != core::status::ok) {
    error = "--view '" + spec + "': want [HOST:]PORT, port 0..65535 (0 = any free port)";
    return false;
  }
  if (!bind.empty() && ep.host != bind) {
    error = "--view " + spec + " names host '" + ep.host + "' but --bind is '" + bind + "': give the host once";
    return false;
  }
  if (bind.empty() && !posix::is_loopback(ep)) {
    error = "--view " + spec + " would listen beyond this machine (not a loopback address); to allow it, say so: --bind " +
            ep.host + " --view " + std::to_string(ep.port);
    return false;
  }
  out.host = ep.host;
  out.port = ep.port;
  out.remote = !bind.empty();
  return true;
}

}  // namespace rprime::view
