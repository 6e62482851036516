// The view's HTTP server over real sockets: what it serves, what it
// refuses, many browsers at once, and a browser that never reads.
#include <catch2/catch.hpp>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <httplib.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "rprime/view/server.hpp"

using namespace rprime;
using namespace std::chrono_literals;

namespace {

// Publishes a frame every 5 ms on its own thread while alive.
struct writer {
  view::publisher pub;
  std::atomic<bool> stop{false};
  std::atomic<std::uint64_t> frames{0};
  std::thread t;
  writer(const writer&) = delete;
  writer& operator=(const writer&) = delete;
  writer(writer&&) = delete;
  writer& operator=(writer&&) = delete;
  writer() {
    t = std::thread([this] {
      std::uint64_t i = 0;
      while (!stop.load()) {
        view::snapshot s;
        s.step = ++i;
        s.x_mm = static_cast<double>(i);
        (void)pub.try_publish(s);
        frames.fetch_add(1);
        std::this_thread::sleep_for(5ms);
      }
    });
  }
  ~writer() {
    stop = true;
    t.join();
  }
};

// A TCP socket connected to 127.0.0.1:port, with SO_RCVBUF set first
// when rcvbuf > 0 (a small window: a browser that stops reading).
int connect_loopback(std::uint16_t port, int rcvbuf = 0) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  REQUIRE(fd >= 0);
  if (rcvbuf > 0) (void)::setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &rcvbuf, sizeof rcvbuf);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  REQUIRE(::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0);
  return fd;
}

// The status code of a raw request line sent as is (no client-side normalising).
int raw_status(std::uint16_t port, const std::string& target) {
  const int fd = connect_loopback(port);
  const std::string req = "GET " + target + " HTTP/1.1\r\nHost: localhost\r\nConnection: close\r\n\r\n";
  REQUIRE(::send(fd, req.data(), req.size(), MSG_NOSIGNAL) == static_cast<ssize_t>(req.size()));
  char buf[64] = {};
  const ssize_t n = ::recv(fd, buf, sizeof buf - 1, 0);
  ::close(fd);
  const std::string head(buf, n > 0 ? static_cast<std::size_t>(n) : 0);
  if (head.rfind("HTTP/1.1 ", 0) != 0) return -1;
  return std::stoi(head.substr(9, 3));
}

view::server_config loopback_any_port() {
  view::server_config c;
  c.host = "127.0.0.1";
  c.port = 0;
  return c;
}

// One request before clients on several threads. httplib builds
// function-local static regexes on first use, in its uninstrumented
// libcpp-httplib.so, whose guard TSan cannot see, with template code
// instantiated (and instrumented) here: their first concurrent use would be
// a false race report under TSan (tsan_suppressions.cpp covers the rest).
// After one request they exist, and the thread pool's locks order the rest.
void warm_up(std::uint16_t port) {
  httplib::Client cli("127.0.0.1", port);
  const auto r = cli.Get("/info.json");
  REQUIRE(r);
  REQUIRE(r->status == 200);
}

// Serves `w`'s frames live with `world` as /world.json on `cfg`, and makes
// the first request (warm_up).
void start_live(view::server& srv, writer& w, const std::string& world = "{}", const char* source = "sim",
                const view::server_config& cfg = loopback_any_port()) {
  srv.serve_live(w.pub, world, source);
  REQUIRE(srv.start(cfg).ok());
  warm_up(srv.port());
}

// Reads `want` snapshot events from /events; returns their seqs.
std::vector<std::uint64_t> read_events(std::uint16_t port, std::size_t want) {
  httplib::Client cli("127.0.0.1", port);
  cli.set_read_timeout(5, 0);
  std::vector<std::uint64_t> seqs;
  std::string buffer;
  (void)cli.Get("/events", [&](const char* data, std::size_t len) {
    buffer.append(data, len);
    for (std::size_t end = 0; (end = buffer.find("\n\n")) != std::string::npos;) {
      const std::string event = buffer.substr(0, end);
      buffer.erase(0, end + 2);
      const std::size_t d = event.find("data: ");
      if (d == std::string::npos) continue;
      const auto j = nlohmann::json::parse(event.substr(d + 6));
      if (j.at("schema") != "rprime-view/1") return false;
      seqs.push_back(j.at("seq").get<std::uint64_t>());
    }
    return seqs.size() < want;
  });
  return seqs;
}

}  // namespace

TEST_CASE("view addresses are loopback by default and another host needs bind") {
  view::server_config c;
  REQUIRE(view::parse_view_address("8090", "", c).ok());
  CHECK(c.host == "127.0.0.1");
  CHECK(c.port == 8090);
  CHECK_FALSE(c.remote);
  REQUIRE(view::parse_view_address("0", "", c).ok());
  CHECK(c.port == 0);
  const auto refused = view::parse_view_address("0.0.0.0:8090", "", c);
  REQUIRE_FALSE(refused.ok());
  CHECK(refused.error().message.find("--bind") != std::string::npos);
  REQUIRE(view::parse_view_address("8091", "0.0.0.0", c).ok());
  CHECK(c.host == "0.0.0.0");
  CHECK(c.remote);
  CHECK_FALSE(view::parse_view_address("127.0.0.1:8091", "0.0.0.0", c).ok());
  CHECK_FALSE(view::parse_view_address("nope", "", c).ok());
  CHECK_FALSE(view::parse_view_address("70000", "", c).ok());
}

TEST_CASE("live mode serves the page, the world and the stream and nothing else") {
  writer w;
  view::server srv;
  srv.serve_live(w.pub, R"({"name":"room"})", "train");
  REQUIRE(srv.start(loopback_any_port()).ok());
  httplib::Client cli("127.0.0.1", srv.port());
  auto page = cli.Get("/");
  REQUIRE(page);
  CHECK(page->status == 200);
  CHECK(page->body.find("<canvas") != std::string::npos);
  for (const char* f : {"/view.js", "/view.css"}) {
    auto r = cli.Get(f);
    REQUIRE(r);
    CHECK(r->status == 200);
  }
  auto info = cli.Get("/info.json");
  REQUIRE(info);
  CHECK(nlohmann::json::parse(info->body)["mode"] == "live");
  auto world = cli.Get("/world.json");
  REQUIRE(world);
  CHECK(world->body == R"({"name":"room"})");
  std::this_thread::sleep_for(20ms);
  auto snap = cli.Get("/snapshot.json");
  REQUIRE(snap);
  CHECK(nlohmann::json::parse(snap->body)["schema"] == "rprime-view/1");

  CHECK(raw_status(srv.port(), "/../../etc/passwd") == 404);
  CHECK(raw_status(srv.port(), "/%2e%2e/%2e%2e/etc/passwd") == 404);
  CHECK(raw_status(srv.port(), "/index.html") == 404);  // served as "/" only
  CHECK(raw_status(srv.port(), "/trajectory.csv") == 404);  // replay only
  CHECK(raw_status(srv.port(), "/nope") == 404);
  CHECK(raw_status(srv.port(), "/" + std::string(2000, 'a')) == 400);
  CHECK(raw_status(srv.port(), "/" + std::string(20000, 'a')) == 400);
  CHECK(srv.stats().rejected >= 7);
  srv.stop();
}

TEST_CASE("twenty browsers at once each get the stream") {
  writer w;
  view::server srv;
  start_live(srv, w);
  constexpr std::size_t browsers = 20;
  std::vector<std::vector<std::uint64_t>> got(browsers);
  std::vector<std::thread> threads;
  threads.reserve(browsers);
  for (std::size_t i = 0; i < browsers; ++i) threads.emplace_back([&, i] { got[i] = read_events(srv.port(), 3); });
  for (auto& t : threads) t.join();
  for (const auto& seqs : got) {
    REQUIRE(seqs.size() == 3);
    CHECK(seqs[0] < seqs[1]);
    CHECK(seqs[1] < seqs[2]);
  }
  // Each stream counted its first two events before writing its third (the
  // third's count may land after the browser hung up).
  CHECK(srv.stats().events_sent >= 2 * browsers);
  srv.stop();
}

TEST_CASE("a browser that never reads blocks neither the writer nor other browsers") {
  writer w;
  view::server srv;
  start_live(srv, w);
  // A stuck browser: asks for the stream and never reads a byte.
  const int fd = connect_loopback(srv.port(), 4096);
  const std::string req = "GET /events HTTP/1.1\r\nHost: localhost\r\n\r\n";
  REQUIRE(::send(fd, req.data(), req.size(), MSG_NOSIGNAL) > 0);
  const std::uint64_t before = w.frames.load();
  const auto seqs = read_events(srv.port(), 5);
  REQUIRE(seqs.size() == 5);
  CHECK(seqs.back() > seqs.front());  // new frames kept coming: the writer kept going meanwhile
  CHECK(w.frames.load() > before);
  ::close(fd);
  srv.stop();
}

TEST_CASE("streams beyond max_streams are refused, not queued") {
  writer w;
  view::server srv;
  auto cfg = loopback_any_port();
  cfg.max_streams = 2;
  start_live(srv, w, "{}", "sim", cfg);
  std::atomic<bool> hold{true};
  auto holder = [&] {
    httplib::Client cli("127.0.0.1", srv.port());
    (void)cli.Get("/events", [&](const char*, std::size_t) { return hold.load(); });
  };
  std::thread a(holder), b(holder);
  for (int i = 0; i < 200 && srv.stats().streams_open < 2; ++i) std::this_thread::sleep_for(10ms);
  REQUIRE(srv.stats().streams_open == 2);
  CHECK(raw_status(srv.port(), "/events") == 503);
  hold = false;
  a.join();
  b.join();
  srv.stop();
}

TEST_CASE("replay serves the run folder's two files and nothing else of it") {
  const auto dir = std::filesystem::temp_directory_path() / ("rprime-view-test-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "world.json") << R"({"name":"x"})";
  std::ofstream(dir / "trajectory.csv") << "arm,seed,step\nr,1,0\n";
  std::ofstream(dir / "secret.txt") << "no";
  view::server srv;
  REQUIRE(srv.serve_replay(dir.string()).ok());
  REQUIRE(srv.start(loopback_any_port()).ok());
  httplib::Client cli("127.0.0.1", srv.port());
  auto t = cli.Get("/trajectory.csv");
  REQUIRE(t);
  CHECK(t->status == 200);
  CHECK(t->body == "arm,seed,step\nr,1,0\n");
  auto info = cli.Get("/info.json");
  REQUIRE(info);
  CHECK(nlohmann::json::parse(info->body)["mode"] == "replay");
  CHECK(raw_status(srv.port(), "/secret.txt") == 404);
  CHECK(raw_status(srv.port(), "/events") == 404);
  CHECK(raw_status(srv.port(), "/../" + dir.filename().string() + "/secret.txt") == 404);
  srv.stop();

  view::server empty;
  std::filesystem::remove(dir / "trajectory.csv");
  const auto no_trajectory = empty.serve_replay(dir.string());
  REQUIRE_FALSE(no_trajectory.ok());
  CHECK(no_trajectory.error().message.find("trajectory.csv") != std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST_CASE("a port in use is an error, not a crash") {
  writer w;
  view::server a, b;
  a.serve_live(w.pub, "{}", "sim");
  b.serve_live(w.pub, "{}", "sim");
  REQUIRE(a.start(loopback_any_port()).ok());
  auto cfg = loopback_any_port();
  cfg.port = a.port();
  const auto in_use = b.start(cfg);
  REQUIRE_FALSE(in_use.ok());
  CHECK(in_use.error().message.find("cannot listen") != std::string::npos);
}
