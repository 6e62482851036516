// tcp_server sessions (found by the fuzz seed captures, fuzz/tools/
// capture_psos.py): a client that connects and writes at once must not have
// its first bytes read in the same read() that accepts it. rprime-sim resets
// the PSOS session when session() changes between polls; when the accepting
// read also returned the client's SYNC0, the server echoed it and then the
// reset threw the handshake away, so every TCP client over --lockstep lost
// 1.5 s to three SYNC1 timeouts before connecting.
#include <catch2/catch.hpp>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdint>

#include "rprime/posix/tcp.hpp"

using namespace rprime;

namespace {

// A plain blocking client socket connected to 127.0.0.1:port; -1 on failure.
int connect_to(std::uint16_t port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) return -1;
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) {
    ::close(fd);
    return -1;
  }
  return fd;
}

}  // namespace

TEST_CASE("tcp_server: the read that accepts a client returns none of its bytes", "[psos][posix][tcp]") {
  posix::tcp_server server;
  REQUIRE(server.listen({"127.0.0.1", 0}) == core::status::ok);
  const int client = connect_to(server.port());
  REQUIRE(client >= 0);
  const std::uint8_t sync0[6] = {0xFA, 0xFB, 0x03, 0x00, 0x00, 0x00};
  REQUIRE(::write(client, sync0, sizeof sync0) == static_cast<ssize_t>(sizeof sync0));
  ::usleep(20000);  // the bytes are queued on the accepted socket before the first read

  std::uint8_t buf[64];
  CHECK(server.session() == 0);
  const core::result<std::size_t> first = server.read(buf, sizeof buf);
  REQUIRE(first.ok());
  CHECK(first.value() == 0);      // accepted, nothing delivered yet
  CHECK(server.session() == 1);   // the caller can reset before the first byte
  std::size_t got = 0;
  for (int i = 0; i < 200 && got < sizeof sync0; ++i) {
    const core::result<std::size_t> r = server.read(buf + got, sizeof buf - got);
    REQUIRE(r.ok());
    got += r.value();
    if (got < sizeof sync0) ::usleep(1000);
  }
  CHECK(got == sizeof sync0);
  CHECK(server.session() == 1);
  ::close(client);
}
