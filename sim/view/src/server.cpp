#include "rprime/view/server.hpp"

#include <httplib.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "rprime/posix/tcp.hpp"
#include "rprime/view/json.hpp"
#include "rprime/view/request_check.hpp"
#include "rprime/view/web_files.hpp"

namespace rprime::view {
namespace {

// A stream with nothing new for this long gets an SSE comment, so proxies
// and the browser see the connection alive.
constexpr std::chrono::seconds keepalive_every{10};
// How often a stream looks for a new frame.
constexpr std::chrono::milliseconds poll_every{5};
// Largest run-folder file replay serves, bytes.
constexpr std::uintmax_t max_replay_file = std::uintmax_t{512} << 20;

std::string event_text(const snapshot& s) {
  return "id: " + std::to_string(s.seq) + "\nevent: snapshot\ndata: " + snapshot_json(s).dump() + "\n\n";
}

bool read_file(const std::filesystem::path& p, std::string& out) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(p, ec);
  if (ec || size > max_replay_file) return false;
  std::ifstream in(p, std::ios::binary);
  if (!in) return false;
  std::ostringstream text;
  text << in.rdbuf();
  out = text.str();
  return static_cast<bool>(in) || in.eof();
}

}  // namespace

struct server::impl {
  httplib::Server http;
  std::thread thread;
  web_files files;
  server_config cfg;
  std::uint16_t bound_port = 0;
  bool running = false;
  // Live.
  const publisher* pub = nullptr;
  std::string world;
  std::string source;
  // Replay.
  std::string replay_dir;
  // Counters.
  std::atomic<bool> stopping{false};
  std::atomic<std::uint64_t> requests{0};
  std::atomic<std::uint64_t> rejected{0};
  std::atomic<std::uint64_t> events_sent{0};
  std::atomic<std::uint32_t> streams{0};

  void routes();
  void events(httplib::Response& res);
};

void server::impl::routes() {
  http.set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
    requests.fetch_add(1, std::memory_order_relaxed);
    switch (check_target(req.target, req.path)) {
      case target_verdict::ok: return httplib::Server::HandlerResponse::Unhandled;
      case target_verdict::not_found: res.status = 404; break;
      case target_verdict::bad_request: res.status = 400; break;
    }
    return httplib::Server::HandlerResponse::Handled;
  });
  // Every refusal (ours or httplib's: URI or headers too long, body too
  // large) is a short text; the sizes are all 400.
  http.set_error_handler([this](const httplib::Request&, httplib::Response& res) {
    rejected.fetch_add(1, std::memory_order_relaxed);
    if (res.status == 413 || res.status == 414 || res.status == 431) res.status = 400;
    const char* why = res.status == 404 ? "not found" : res.status == 503 ? "too many streams" : "bad request";
    res.set_content(std::to_string(res.status) + " " + why + "\n", "text/plain");
  });
  for (const auto& [route, file] : files) {
    const web_file* f = &file;
    http.Get(route, [f](const httplib::Request&, httplib::Response& res) {
      res.set_header("Cache-Control", "no-cache");
      res.set_content(f->content, f->mime.c_str());
    });
  }
  http.Get("/info.json", [this](const httplib::Request&, httplib::Response& res) {
    nlohmann::ordered_json j;
    j["schema"] = schema;
    j["mode"] = pub != nullptr ? "live" : "replay";
    j["source"] = pub != nullptr ? source : std::string("replay");
    res.set_header("Cache-Control", "no-cache");
    res.set_content(j.dump(), "application/json");
  });
  if (pub != nullptr) {
    http.Get("/world.json", [this](const httplib::Request&, httplib::Response& res) {
      res.set_content(world, "application/json");
    });
    http.Get("/snapshot.json", [this](const httplib::Request&, httplib::Response& res) {
      snapshot s;
      if (!pub->read(s, 0)) {
        res.status = 503;
        return;
      }
      res.set_header("Cache-Control", "no-cache");
      res.set_content(snapshot_json(s).dump(), "application/json");
    });
    http.Get("/events", [this](const httplib::Request&, httplib::Response& res) { events(res); });
  } else {
    for (const char* name : {"world.json", "trajectory.csv"}) {
      const std::string file = name;
      http.Get("/" + file, [this, file](const httplib::Request&, httplib::Response& res) {
        std::string text;
        if (!read_file(std::filesystem::path(replay_dir) / file, text)) {
          res.status = 404;
          return;
        }
        res.set_header("Cache-Control", "no-cache");
        res.set_content(text, file.ends_with(".json") ? "application/json" : "text/csv");
      });
    }
  }
}

void server::impl::events(httplib::Response& res) {
  if (streams.fetch_add(1) >= cfg.max_streams) {
    streams.fetch_sub(1);
    res.status = 503;
    return;
  }
  res.set_header("Cache-Control", "no-cache");
  res.set_header("X-Accel-Buffering", "no");
  struct stream_state {
    std::uint64_t last = 0;
    bool greeted = false;
    std::chrono::steady_clock::time_point next_send{};
  };
  auto st = std::make_shared<stream_state>();
  res.set_chunked_content_provider(
      "text/event-stream",
      [this, st](std::size_t, httplib::DataSink& sink) {
        if (!st->greeted) {
          st->greeted = true;
          const std::string hello = "retry: 1000\n\n";
          return sink.write(hello.data(), hello.size());
        }
        // Poll often (a new frame goes out within poll_every), send at
        // most one frame per stream_interval_ms.
        const auto give_up = std::chrono::steady_clock::now() + keepalive_every;
        if (st->next_send > std::chrono::steady_clock::now()) std::this_thread::sleep_until(st->next_send);
        snapshot s;
        while (!stopping.load(std::memory_order_acquire)) {
          if (pub->read(s, st->last)) {
            st->last = s.seq;
            const std::string text = event_text(s);
            if (!sink.write(text.data(), text.size())) return false;
            events_sent.fetch_add(1, std::memory_order_relaxed);
            st->next_send = std::chrono::steady_clock::now() + std::chrono::milliseconds(cfg.stream_interval_ms);
            return true;
          }
          if (std::chrono::steady_clock::now() >= give_up) {
            const std::string ping = ": alive\n\n";
            return sink.write(ping.data(), ping.size());
          }
          std::this_thread::sleep_for(poll_every);
        }
        sink.done();
        return true;
      },
      [this](bool) { streams.fetch_sub(1); });
}

server::server() : impl_(std::make_unique<impl>()) {}

server::~server() { stop(); }

void server::serve_live(const publisher& p, std::string world_json, std::string source) {
  impl_->pub = &p;
  impl_->world = std::move(world_json);
  impl_->source = std::move(source);
}

posix::result<void> server::serve_replay(const std::string& dir) {
  std::error_code ec;
  for (const char* name : {"world.json", "trajectory.csv"}) {
    if (!std::filesystem::is_regular_file(std::filesystem::path(dir) / name, ec)) {
      return posix::error{"'" + dir + "' has no " + name + " (a folder written by rprime train, eval or experiment)"};
    }
  }
  impl_->pub = nullptr;
  impl_->replay_dir = dir;
  return {};
}

posix::result<void> server::start(const server_config& cfg) {
  impl& m = *impl_;
  if (m.running) {
    return posix::error{"the view server is already running"};
  }
  if (m.pub == nullptr && m.replay_dir.empty()) {
    return posix::error{"the view server has nothing to serve"};
  }
  if (auto loaded = load_web_files(cfg.web_root, m.files); !loaded) return loaded;
  m.cfg = cfg;
  const std::size_t threads = std::size_t{cfg.max_streams} + 8;
  m.http.new_task_queue = [threads] { return new httplib::ThreadPool(threads); };
  m.http.set_keep_alive_max_count(20);
  m.http.set_keep_alive_timeout(2);
  m.http.set_read_timeout(3, 0);
  m.http.set_write_timeout(static_cast<time_t>(cfg.write_timeout_s), 0);
  m.http.set_payload_max_length(4096);
  // SO_REUSEADDR only: httplib's default adds SO_REUSEPORT, which would let
  // a second view share (and steal connections from) a port in use.
  m.http.set_socket_options([](socket_t sock) { (void)posix::set_reuse_address(sock); });
  m.routes();
  int port = cfg.port;
  if (cfg.port == 0) {
    port = m.http.bind_to_any_port(cfg.host);
    if (port <= 0) {
      return posix::error{"cannot listen on " + cfg.host + " (any port)"};
    }
  } else if (!m.http.bind_to_port(cfg.host, cfg.port)) {
    return posix::error{"cannot listen on " + cfg.host + ":" + std::to_string(cfg.port) +
                        ": address in use or not permitted"};
  }
  m.bound_port = static_cast<std::uint16_t>(port);
  m.stopping.store(false);
  m.thread = std::thread([&m] { (void)m.http.listen_after_bind(); });
  m.running = true;
  // httplib's stop() does nothing before the loop runs: wait for it, so a
  // stop() right after start() cannot leave the thread listening for ever.
  for (int i = 0; i < 5000 && !m.http.is_running(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  return {};
}

std::uint16_t server::port() const { return impl_->bound_port; }

std::string server::url() const {
  const std::string& h = impl_->cfg.host;
  const bool v6 = h.find(':') != std::string::npos;
  return "http://" + (v6 ? "[" + h + "]" : h) + ":" + std::to_string(impl_->bound_port) + "/";
}

server_stats server::stats() const {
  server_stats s;
  s.requests = impl_->requests.load();
  s.rejected = impl_->rejected.load();
  s.events_sent = impl_->events_sent.load();
  s.streams_open = impl_->streams.load();
  return s;
}

void server::stop() {
  impl& m = *impl_;
  if (!m.running) return;
  m.stopping.store(true, std::memory_order_release);
  m.http.stop();
  if (m.thread.joinable()) m.thread.join();
  m.running = false;
}

}  // namespace rprime::view
