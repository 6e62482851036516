// The only file in rprime that includes the BSD socket headers.
#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <string>

#include "rprime/posix/tcp.hpp"

namespace rprime::posix {
namespace {

// Resolves ep into a sockaddr (IPv4 or IPv6). Returns: ok; not_found.
status resolve(const endpoint& ep, sockaddr_storage& out, socklen_t& len, bool passive) {
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  hints.ai_flags = passive ? AI_PASSIVE : 0;
  addrinfo* res = nullptr;
  const std::string port = std::to_string(ep.port);
  if (::getaddrinfo(ep.host.c_str(), port.c_str(), &hints, &res) != 0 || res == nullptr) return status::not_found;
  len = res->ai_addrlen;
  __builtin_memcpy(&out, res->ai_addr, res->ai_addrlen);
  ::freeaddrinfo(res);
  return status::ok;
}

bool loopback_addr(const sockaddr* a) {
  // Copied out, not cast: a sockaddr* carries sockaddr's 2-byte alignment
  // only (armhf's -Wcast-align).
  if (a->sa_family == AF_INET) {
    sockaddr_in in{};
    __builtin_memcpy(&in, a, sizeof in);
    return (ntohl(in.sin_addr.s_addr) >> 24) == 127u;
  }
  if (a->sa_family == AF_INET6) {
    sockaddr_in6 in6{};
    __builtin_memcpy(&in6, a, sizeof in6);
    if (IN6_IS_ADDR_LOOPBACK(&in6.sin6_addr)) return true;
    return IN6_IS_ADDR_V4MAPPED(&in6.sin6_addr) && in6.sin6_addr.s6_addr[12] == 127u;
  }
  return false;
}

// "HOST:PORT" of a peer address.
std::string describe(const sockaddr_storage& a) {
  char host[INET6_ADDRSTRLEN] = "?";
  std::uint16_t port = 0;
  if (a.ss_family == AF_INET) {
    sockaddr_in in{};
    __builtin_memcpy(&in, &a, sizeof in);
    ::inet_ntop(AF_INET, &in.sin_addr, host, sizeof host);
    port = ntohs(in.sin_port);
  } else if (a.ss_family == AF_INET6) {
    sockaddr_in6 in6{};
    __builtin_memcpy(&in6, &a, sizeof in6);
    ::inet_ntop(AF_INET6, &in6.sin6_addr, host, sizeof host);
    port = ntohs(in6.sin6_port);
  }
  return std::string(host) + ":" + std::to_string(port);
}

void no_delay(int fd) {
  const int one = 1;
  ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
}

}  // namespace

status parse_endpoint(const std::string& text, endpoint& out, const std::string& fallback_host, bool allow_zero) {
  std::string host = fallback_host;
  std::string port = text;
  const auto colon = text.rfind(':');
  if (colon != std::string::npos) {
    host = text.substr(0, colon);
    port = text.substr(colon + 1);
    if (host.size() >= 2 && host.front() == '[' && host.back() == ']') host = host.substr(1, host.size() - 2);
  }
  if (host.empty() || port.empty() || port.size() > 5) return status::invalid_argument;
  for (const char c : port) {
    if (c < '0' || c > '9') return status::invalid_argument;
  }
  const long p = std::strtol(port.c_str(), nullptr, 10);
  if (p < (allow_zero ? 0 : 1) || p > 65535) return status::invalid_argument;
  out.host = host;
  out.port = static_cast<std::uint16_t>(p);
  return status::ok;
}

bool is_loopback(const endpoint& ep) {
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  hints.ai_flags = AI_PASSIVE;
  addrinfo* res = nullptr;
  const std::string port = std::to_string(ep.port);
  if (ep.host.empty() || ::getaddrinfo(ep.host.c_str(), port.c_str(), &hints, &res) != 0 || res == nullptr) {
    return false;
  }
  bool all = true;
  for (const addrinfo* p = res; p != nullptr; p = p->ai_next) all = all && loopback_addr(p->ai_addr);
  ::freeaddrinfo(res);
  return all;
}

status tcp_client::open() {
  last_try_ms_ = clock_.now_ms();
  sockaddr_storage addr{};
  socklen_t len = 0;
  if (const status s = resolve(ep_, addr, len, false); s != status::ok) return s;
  const int fd = ::socket(addr.ss_family, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) return status::io_error;
  no_delay(fd);
  if (::connect(fd, reinterpret_cast<const sockaddr*>(&addr), len) != 0 && errno != EINPROGRESS) {
    refused_ = errno == ECONNREFUSED;
    ::close(fd);
    reset(-1, fd_kind::socket);
    return status::io_error;
  }
  reset(fd, fd_kind::socket);
  connecting_ = true;
  return status::ok;
}

bool tcp_client::ready() {
  if (is_open() && !hung_up()) {
    if (!connecting_) return true;
    pollfd p{fd(), POLLOUT, 0};
    if (::poll(&p, 1, 0) <= 0) return false;
    int err = 0;
    socklen_t len = sizeof err;
    if (::getsockopt(fd(), SOL_SOCKET, SO_ERROR, &err, &len) == 0 && err == 0) {
      connecting_ = false;
      refused_ = false;
      ++connects_;
      return true;
    }
    refused_ = err == ECONNREFUSED;
    reset(-1, fd_kind::socket);
  }
  if (hal::elapsed_ms(last_try_ms_, clock_.now_ms()) >= retry_ms_) (void)open();
  return false;
}

result<std::size_t> tcp_client::do_write(const std::uint8_t* data, std::size_t n) {
  if (!ready()) return status::link_down;
  const ssize_t w = ::send(fd(), data, n, MSG_NOSIGNAL);
  if (w >= 0) return static_cast<std::size_t>(w);
  if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return std::size_t{0};
  reset(-1, fd_kind::socket);
  return status::link_down;
}

status tcp_client::do_reopen() {
  reset(-1, fd_kind::socket);
  connecting_ = false;
  return open();
}

result<std::size_t> tcp_client::do_read(std::uint8_t* buf, std::size_t n) {
  if (!ready()) return status::link_down;
  return fd_stream::do_read(buf, n);
}

bool set_reuse_address(int fd) {
  const int one = 1;
  return ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one) == 0;
}

tcp_server::~tcp_server() {
  if (listen_fd_ >= 0) ::close(listen_fd_);
}

status tcp_server::listen(const endpoint& ep, bool allow_remote) {
  sockaddr_storage addr{};
  socklen_t len = 0;
  if (const status s = resolve(ep, addr, len, true); s != status::ok) return s;
  if (!allow_remote && !loopback_addr(reinterpret_cast<const sockaddr*>(&addr))) return status::invalid_argument;
  const int fd = ::socket(addr.ss_family, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) return status::io_error;
  (void)set_reuse_address(fd);
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&addr), len) != 0 || ::listen(fd, listen_backlog) != 0) {
    ::close(fd);
    return status::io_error;
  }
  sockaddr_storage bound{};
  socklen_t blen = sizeof bound;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&bound), &blen);
  port_ = bound.ss_family == AF_INET6 ? ntohs(reinterpret_cast<sockaddr_in6*>(&bound)->sin6_port)
                                      : ntohs(reinterpret_cast<sockaddr_in*>(&bound)->sin_port);
  listen_fd_ = fd;
  return status::ok;
}

void tcp_server::accept_one() {
  if (listen_fd_ < 0) return;
  sockaddr_storage a{};
  socklen_t len = sizeof a;
  const int c = ::accept4(listen_fd_, reinterpret_cast<sockaddr*>(&a), &len, SOCK_NONBLOCK | SOCK_CLOEXEC);
  if (c < 0) return;
  no_delay(c);
  reset(c, fd_kind::socket);
  peer_ = describe(a);
  ++sessions_;
}

std::uint32_t tcp_server::refuse_waiting(std::string* last_peer) {
  if (listen_fd_ < 0 || !has_client()) return 0;
  // A client that has already closed (its EOF not read yet) is no reason
  // to refuse the next one: the next read() ends its session, then accepts.
  pollfd p{fd(), POLLRDHUP, 0};
  if (::poll(&p, 1, 0) > 0 && (p.revents & (POLLRDHUP | POLLHUP | POLLERR)) != 0) return 0;
  std::uint32_t n = 0;
  for (;;) {
    sockaddr_storage a{};
    socklen_t len = sizeof a;
    const int c = ::accept4(listen_fd_, reinterpret_cast<sockaddr*>(&a), &len, SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (c < 0) break;
    ::close(c);
    ++n;
    if (last_peer != nullptr) *last_peer = describe(a);
  }
  refused_ += n;
  return n;
}

void tcp_server::client_gone() {
  reset(-1, fd_kind::socket);
  peer_.clear();
  ++ended_;
}

void tcp_server::drop_client() {
  if (!is_open()) return;
  reset(-1, fd_kind::socket);
  peer_.clear();
}

result<std::size_t> tcp_server::do_write(const std::uint8_t* data, std::size_t n) {
  if (!has_client()) return n;  // nobody listening: dropped
  const ssize_t w = ::send(fd(), data, n, MSG_NOSIGNAL);
  if (w >= 0) return static_cast<std::size_t>(w);
  if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return std::size_t{0};
  client_gone();
  return n;
}

result<std::size_t> tcp_server::do_read(std::uint8_t* buf, std::size_t n) {
  if (!is_open()) {
    // The accepting read returns nothing: a caller that resets its protocol
    // state when session() changes must see the change before the new
    // client's first byte (tests/psos/tcp_session_test.cpp).
    accept_one();
    return std::size_t{0};
  }
  if (hung_up()) {
    client_gone();
    return std::size_t{0};
  }
  const result<std::size_t> r = fd_stream::do_read(buf, n);
  if (!r.ok() || hung_up()) {
    client_gone();
    return std::size_t{0};
  }
  return r;
}

}  // namespace rprime::posix
