// TCP byte streams (BSD sockets): a client that (re)connects to HOST:PORT,
// and a one-client-at-a-time server for the simulator. Both non-blocking.
// Host / embedded Linux only.
#pragma once

#include <cstdint>
#include <string>
#include <utility>

#include "rprime/core/status.hpp"
#include "rprime/hal/clock.hpp"
#include "rprime/posix/fd_stream.hpp"

namespace rprime::posix {

// A TCP host and port.
struct endpoint {
  std::string host = "127.0.0.1";  // name or address; IPv6 without brackets
  std::uint16_t port = 8101;  // the Pioneer simulators' port
};

// Parses "[HOST:]PORT" (a bare port keeps `fallback_host`; IPv6 hosts in
// brackets). Port 0 (any free port, for listeners) only with `allow_zero`.
// Returns: ok; invalid_argument if the port is not 1..65535 or host empty.
status parse_endpoint(const std::string& text, endpoint& out, const std::string& fallback_host = "127.0.0.1",
                      bool allow_zero = false);

// true when every address `ep.host` resolves to is a loopback address
// (127.0.0.0/8, ::1, ::ffff:127.x.y.z): a listener there is reachable only
// from this machine. false for wildcards (0.0.0.0, ::), other addresses
// and names that do not resolve.
bool is_loopback(const endpoint& ep);

// Sets SO_REUSEADDR (and nothing else: no SO_REUSEPORT, which would let a
// second listener share the port) on the socket `fd`, so that a listener
// can bind again while old connections linger in TIME_WAIT. Returns false
// if the option could not be set.
bool set_reuse_address(int fd);

// A TCP client stream. read()/write() return link_down until connected;
// after the peer closes it reconnects at most every `retry_ms` on `clock`.
class tcp_client final : public fd_stream {
 public:
  // To `ep`, retrying every `retry_ms` on `clock` (which must outlive it). Call open().
  tcp_client(endpoint ep, const hal::clock& clock, hal::millis retry_ms = 250)
      : ep_(std::move(ep)), clock_(clock), retry_ms_(retry_ms) {}

  // Resolves the host and starts connecting. Returns: ok (maybe still in
  // progress); not_found if the host does not resolve; io_error otherwise.
  status open();
  // true while a connection is up.
  [[nodiscard]] bool connected() const { return is_open() && !connecting_ && !hung_up(); }
  // Connections made so far (reconnects included).
  [[nodiscard]] std::uint32_t connects() const { return connects_; }
  // true when the last connect attempt was refused (nobody listens there).
  [[nodiscard]] bool refused() const { return refused_; }

 private:
  result<std::size_t> do_write(const std::uint8_t* data, std::size_t n) override;
  result<std::size_t> do_read(std::uint8_t* buf, std::size_t n) override;
  // Closes the connection and connects again at once.
  status do_reopen() override;
  bool ready();

  endpoint ep_;
  const hal::clock& clock_;
  hal::millis retry_ms_;
  hal::millis last_try_ms_ = 0;
  bool connecting_ = false;
  bool refused_ = false;
  std::uint32_t connects_ = 0;
};

// Listens on an endpoint and serves one client at a time: read() returns 0
// while nobody is connected; write() drops bytes then. A new client
// increments session(); the read() that accepts it returns 0, so a caller
// checking session() between reads sees the change before its first byte.
// A client that closes (EOF, reset) increments ended() at once. While one
// client is connected, refuse_waiting() accepts and closes any other at
// once, so no second client waits in silence and no connection is kept
// for later (its bytes are never read).
class tcp_server final : public fd_stream {
 public:
  // Pending connections the kernel keeps while the server is busy.
  static constexpr int listen_backlog = 64;

  tcp_server() = default;
  ~tcp_server() override;
  tcp_server(const tcp_server&) = delete;  // owns a descriptor
  tcp_server& operator=(const tcp_server&) = delete;

  // Binds and listens (SO_REUSEADDR). Loopback only unless `allow_remote`
  // (the caller's explicit choice, e.g. rprime-sim --bind): a robot's
  // command port is not exposed to the network by default.
  // Returns: ok; not_found if the host does not resolve; invalid_argument
  // if it is not a loopback address and !allow_remote; io_error (e.g. the
  // port is in use).
  status listen(const endpoint& ep, bool allow_remote = false);
  // The bound port (useful after listening on port 0).
  [[nodiscard]] std::uint16_t port() const { return port_; }
  // The listening descriptor (for poll()), -1 before listen().
  [[nodiscard]] int listen_fd() const { return listen_fd_; }
  // Clients accepted so far.
  [[nodiscard]] std::uint32_t session() const { return sessions_; }
  // Sessions that ended because the client closed (EOF or reset).
  [[nodiscard]] std::uint32_t ended() const { return ended_; }
  // Clients accepted and closed at once because one was connected.
  [[nodiscard]] std::uint32_t refused() const { return refused_; }
  // true while a client is connected.
  [[nodiscard]] bool has_client() const { return is_open() && !hung_up(); }
  // "HOST:PORT" of the connected client ("" when none).
  [[nodiscard]] const std::string& peer() const { return peer_; }

  // While a client is connected: accepts every waiting connection and
  // closes it. Returns: how many were refused now; `last_peer` (if given)
  // gets the address of the last one.
  std::uint32_t refuse_waiting(std::string* last_peer = nullptr);
  // Closes the connected client (the server ended the session); the next
  // read() accepts the next one. Not counted in ended().
  void drop_client();

 private:
  result<std::size_t> do_write(const std::uint8_t* data, std::size_t n) override;
  result<std::size_t> do_read(std::uint8_t* buf, std::size_t n) override;
  void accept_one();
  void client_gone();

  int listen_fd_ = -1;
  std::uint16_t port_ = 0;
  std::uint32_t sessions_ = 0;
  std::uint32_t ended_ = 0;
  std::uint32_t refused_ = 0;
  std::string peer_;
};

}  // namespace rprime::posix
