// The view's HTTP server (cpp-httplib) on its own threads.
//
// Live (serve_live): GET / (the page), /view.js, /view.css, /info.json,
// /world.json, /snapshot.json (the latest frame) and /events, a
// Server-Sent Events stream with one "snapshot" event per new frame (at
// most one per stream_interval_ms per browser; frames in between are
// skipped, never queued). Replay (serve_replay): the page, /info.json and
// the run folder's world.json and trajectory.csv; nothing else of the
// folder. Every other target is 404; "..", a backslash or NUL is 404; a
// target over max_target_chars is 400 (request_check.hpp).
//
// A slow or stuck browser holds only its own connection (writes time out
// after write_timeout_s and the stream closes); the writer of the
// publisher never waits for any of them.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "rprime/posix/result.hpp"
#include "rprime/view/publisher.hpp"

namespace rprime::view {

// Where and how the server listens.
struct server_config {
  std::string host = "127.0.0.1";  // address to listen on
  std::uint16_t port = 8090;       // 0: any free port (see server::port())
  bool remote = false;             // allow a non-loopback host (--bind)
  std::uint32_t max_streams = 32;  // concurrent /events streams; more get 503
  std::uint32_t stream_interval_ms = 40;  // a stream sends at most one frame per this (the publisher's gate is 20 Hz)
  std::uint32_t write_timeout_s = 2;      // a browser that takes no data this long is dropped
  std::string web_root;            // the page's folder; "" = find_web_root()
};

// Parses "[HOST:]PORT" for --view with the --bind rule of rprime-sim's
// --tcp: a bare port listens on `bind` (127.0.0.1 without it); a host that
// is not loopback needs `bind` naming it. Sets out's host, port and remote,
// or fails saying what is wrong with the address.
posix::result<void> parse_view_address(const std::string& spec, const std::string& bind, server_config& out);

// Counters of a running server.
struct server_stats {
  std::uint64_t requests = 0;        // requests answered
  std::uint64_t rejected = 0;        // 400/404/503 answers
  std::uint64_t events_sent = 0;     // snapshot events written, all streams
  std::uint32_t streams_open = 0;    // /events streams now
};

// The HTTP server. Not copyable; stop() (or the destructor) ends it.
class server {
 public:
  server();
  ~server();
  server(const server&) = delete;
  server& operator=(const server&) = delete;

  // Live mode: frames from `p` (which must outlive the server) and the
  // map `world_json` (view::world_json text). `source` labels the page.
  void serve_live(const publisher& p, std::string world_json, std::string source);
  // Replay mode: the run folder `dir`. Fails when it has no world.json or
  // trajectory.csv.
  posix::result<void> serve_replay(const std::string& dir);

  // Loads the page's files, binds and starts serving on a thread. Fails
  // saying why (page missing, address refused, port in use).
  posix::result<void> start(const server_config& cfg);
  // The port listened on (after start()).
  [[nodiscard]] std::uint16_t port() const;
  // "http://HOST:PORT/" to print (after start()).
  [[nodiscard]] std::string url() const;
  // Counters so far.
  [[nodiscard]] server_stats stats() const;
  // Ends every stream, stops listening and joins the threads. Idempotent.
  void stop();

 private:
  struct impl;
  std::unique_ptr<impl> impl_;
};

}  // namespace rprime::view
