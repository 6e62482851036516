#include "rprime/host/psos_link.hpp"

#include <cstdio>
#include <memory>
#include <string>

#include "rprime/host/interrupt.hpp"
#include "rprime/posix/serial_port.hpp"
#include "rprime/posix/steady_clock.hpp"
#include "rprime/posix/tcp.hpp"
#include "rprime/psos/backend.hpp"

namespace rprime::host {
namespace {

// Longest wait for a SIP before a period ends without one (2.5 SIP periods).
constexpr hal::millis silent_period_ms = 250;
// SIPs in a row reporting the motors disabled (after ENABLE was sent)
// before the run stops: 2 s of a robot's 100 ms cycle, and fewer than the
// phase runner's 30 failing periods, so this message is the one a user sees.
constexpr std::uint32_t motors_off_sips = 20;

// Why the SIPs were refused, e.g. "data 56 bytes; expected 45 for psos1m".
std::string refusal_detail(const psos::client& c) {
  const psos::sip_errors& e = c.stats().sip_rejects;
  std::string d;
  if (e.bad_length > 0) {
    d += std::to_string(e.bad_length) + " by length: data " + std::to_string(e.last_length) + " bytes; expected " +
         std::to_string(e.last_expected) + (e.last_length > e.last_expected ? " (a layout that ends at Digout)" : "") +
         " for " + c.profile().subclass;
  }
  if (e.bad_disc > 0) {
    if (!d.empty()) d += "; ";
    d += std::to_string(e.bad_disc) + " by disc number: disc " + std::to_string(e.last_disc) + " out of range for " +
         c.profile().subclass + " (discs 0.." + std::to_string(c.profile().sonar_count - 1) + ")";
  }
  if (e.bad_type > 0) {
    if (!d.empty()) d += "; ";
    d += std::to_string(e.bad_type) + " by type";
  }
  return d;
}

class psos_link final : public experiment::robot_link {
 public:
  explicit psos_link(psos_link_options po) : po_(po) {}
  ~psos_link() override { close(); }
  psos_link(const psos_link&) = delete;  // owns a descriptor
  psos_link& operator=(const psos_link&) = delete;

  // Opens the serial device or TCP endpoint `o` names.
  posix::result<void> open(const experiment::link_options& o);

  hal::sonar& sonar() override { return bot_->sonar(); }
  hal::motor& motor() override { return bot_->motor(); }
  hal::bump& bump() override { return bot_->bump(); }
  const hal::clock& clock() const override { return clock_; }

  // Starts the handshake and waits for the first SIP.
  posix::result<void> connect() {
    psos::client& c = bot_->link();
    c.start();
    const hal::millis start = clock_.now_ms();
    const auto limit = static_cast<hal::millis>(po_.connect_timeout_s * 1000);
    while (!c.connected() && !experiment::interrupted() && c.state() != psos::link_state::refused &&
           hal::elapsed_ms(start, clock_.now_ms()) < limit) {
      if (tcp_ != nullptr && tcp_->refused() && tcp_->connects() == 0) {
        return posix::error{"--tcp " + tcp_text_ + ": connection refused (nothing listens on " + where_.substr(4) +
                            ")"};
      }
      (void)pump(20);
    }
    if (c.connected()) return {};
    if (c.state() == psos::link_state::refused) {
      return posix::error{"robot '" + std::string(c.robot_name()) + "' (" + c.robot_class() + "/" + c.robot_subclass() +
                          ") on " + where_ + ": unknown robot subclass '" + c.robot_subclass() + "'; known: " +
                          psos::known_subclasses + "; if it is one of these models, say so with --robot-profile NAME"};
    }
    const auto& s = c.stats();
    if (s.sip_rejects.total() > 0) {
      return posix::error{"robot '" + std::string(c.robot_name()) + "' (" + c.robot_class() + "/" + c.robot_subclass() +
                          ") on " + where_ + " answered: " + std::to_string(s.sip_rejects.total()) + " SIPs refused (" +
                          refusal_detail(c) + ")"};
    }
    return posix::error{"no PSOS robot answered on " + where_ + " within " + std::to_string(po_.connect_timeout_s) +
                        " s (state " + psos::to_string(c.state()) + ", " + std::to_string(s.sync_attempts) +
                        " sync attempts, " + std::to_string(c.rx_stats().bytes) + " bytes received)"};
  }

  core::status next_period() override {
    const hal::millis start = clock_.now_ms();
    for (;;) {
      // Ctrl-C, SIGTERM, SIGHUP: return within one pump (the caller stops
      // the robot and closes the link).
      if (experiment::interrupted()) return core::status::link_down;
      if (bot_->link().state() == psos::link_state::idle) return core::status::link_down;
      if (pump(5) && bot_->link_up()) return motors_check();
      const hal::millis waited = hal::elapsed_ms(start, clock_.now_ms());
      // No SIP for 2.5 periods while still connected (the link times out at
      // 1 s): end the period anyway, so the loop ticks on stale data, refuses
      // to drive and stops the robot instead of leaving it on its last command.
      if (bot_->link().connected() && waited >= silent_period_ms) return core::status::ok;
      if (bot_->link().connected() && waited >= 2000) return core::status::timeout;  // cannot happen: link timeout is 1 s
      if (!bot_->link().connected() && waited >= static_cast<hal::millis>(po_.reconnect_s * 1000)) {
        char why[80];
        std::snprintf(why, sizeof why, "gave up reconnecting after %g s (--give-up)", po_.reconnect_s);
        report(why);
        return core::status::link_down;
      }
    }
  }

  void close() override {
    if (closed_ || !bot_) return;
    closed_ = true;
    (void)bot_->close(100);
    report("closed");
  }

  // Counts SIPs in a row with the motors reported disabled; after
  // motors_off_sips of them (ENABLE having been sent) the run stops.
  core::status motors_check() {
    const psos::client& c = bot_->link();
    // PSOS has no motors flag: driven and not moving for as long means the same.
    if (c.odometry_stalled()) {
      if (++stalled_ >= motors_off_sips) {
        std::fprintf(stderr,
                     "rprime: the robot does not move while driven: odometry unchanged and wheel speeds 0 for %u "
                     "SIPs in a row (motor power off, or the wheels blocked). Check the robot and run again.\n",
                     stalled_);
        return core::status::unsupported;
      }
    } else {
      stalled_ = 0;
    }
    if (c.motors_enabled()) {
      motors_off_ = 0;
      return core::status::ok;
    }
    if (++motors_off_ < motors_off_sips) return core::status::ok;
    std::fprintf(stderr,
                 "rprime: motors disabled on the robot (motor button or e-stop): %u SIPs in a row report them off "
                 "after %u ENABLE; nothing was learned or driven meanwhile. Enable the motors and run again.\n",
                 motors_off_, c.stats().enables);
    return core::status::unsupported;
  }

  std::string describe() const override {
    const psos::client& c = bot_->link();
    return std::string("PSOS robot '") + c.robot_name() + "' (" + c.robot_class() + "/" + c.robot_subclass() +
           ") on " + where_;
  }

 private:
  // Waits up to wait_ms for bytes, then polls the robot.
  // Returns: true on a new sensor cycle (a SIP).
  bool pump(int wait_ms) {
    const int fd = stream_->fd();
    (void)posix::wait_readable(&fd, 1, wait_ms);
    const hal::poll_result ev = bot_->poll();
    if (ev.connected) report(bot_->link().stats().connects > 1 ? "reconnected" : "connected");
    if (ev.link_lost) {
      report(bot_->link().lost_by_stream()
                 ? (tcp_ != nullptr ? "LINK LOST (the robot closed the connection): motors stopped, reconnecting"
                                    : "LINK LOST (the serial line hung up): motors stopped, reconnecting")
                 : "LINK LOST (no SIP for 1 s): motors stopped, reconnecting");
    }
    const hal::millis now = clock_.now_ms();
    if (po_.stats_every_s > 0 && hal::elapsed_ms(last_report_ms_, now) >= static_cast<hal::millis>(po_.stats_every_s * 1000)) {
      report(nullptr);
    }
    return ev.new_cycle;
  }

  // One status line: state, SIP rate since the last line, error counters.
  void report(const char* event) {
    const hal::millis now = clock_.now_ms();
    const psos::client& c = bot_->link();
    const auto& s = c.stats();
    const auto& rx = c.rx_stats();
    const hal::millis span = hal::elapsed_ms(last_report_ms_, now);
    const double rate = span > 0 ? 1000.0 * (s.sips - last_sips_) / span : 0.0;
    std::fprintf(stderr,
                 "[psos %s] %s | SIP %.1f/s (%u total) | rx junk %u, bad checksum %u, bad count %u, bad SIP %u | "
                 "losses %u, reconnects %u, stream errors %u%s\n",
                 where_.c_str(), event != nullptr ? event : psos::to_string(c.state()), rate, s.sips, rx.junk_bytes, rx.bad_checksum,
                 rx.count_too_large + rx.count_too_small, s.sip_rejects.total(), s.link_losses,
                 s.connects > 0 ? s.connects - 1 : 0, s.stream_errors,
                 s.sip_rejects.total() > 0 ? (" | refused SIPs: " + refusal_detail(c)).c_str() : "");
    last_report_ms_ = now;
    last_sips_ = s.sips;
  }

  posix::steady_clock clock_;
  std::unique_ptr<posix::fd_stream> stream_;
  std::string where_;
  psos_link_options po_;
  std::unique_ptr<psos::robot> bot_;
  posix::tcp_client* tcp_ = nullptr;  // the stream, when it is TCP
  std::string tcp_text_;
  std::uint32_t motors_off_ = 0;
  std::uint32_t stalled_ = 0;  // SIPs in a row with client::odometry_stalled()
  bool closed_ = false;
  hal::millis last_report_ms_ = 0;
  std::uint32_t last_sips_ = 0;
};

posix::result<void> psos_link::open(const experiment::link_options& o) {
  if (!o.serial.empty()) {
    if (!posix::baud_supported(o.baud)) {
      return posix::error{"--baud " + std::to_string(o.baud) + ": not a supported serial rate (a Pioneer 1 uses 9600)"};
    }
    auto port = std::make_unique<posix::serial_port>();
    const core::status s = port->open(o.serial, o.baud);
    if (s != core::status::ok) {
      return posix::error{"--serial " + o.serial + ": " + port->open_failure(s)};
    }
    port->set_auto_reopen(&clock_, 250);  // e.g. a USB adapter or rprime-sim's pty coming back (never a stale link)
    where_ = o.serial + " at " + std::to_string(o.baud) + " baud";
    stream_ = std::move(port);
  } else {
    posix::endpoint ep;
    if (posix::parse_endpoint(o.tcp, ep) != core::status::ok) {
      return posix::error{"--tcp '" + o.tcp + "': want [HOST:]PORT (port 1..65535)"};
    }
    auto t = std::make_unique<posix::tcp_client>(ep, clock_);
    const core::status s = t->open();
    if (s != core::status::ok) {
      return posix::error{"--tcp " + o.tcp + ": " + (s == core::status::not_found ? "unknown host" : "cannot connect")};
    }
    where_ = "tcp " + ep.host + ":" + std::to_string(ep.port);
    tcp_ = t.get();
    tcp_text_ = o.tcp;
    stream_ = std::move(t);
  }
  psos::client_config cfg;
  if (!o.robot_profile.empty()) {
    cfg.profile = psos::find_profile(o.robot_profile.c_str());
    if (cfg.profile == nullptr) {
      return posix::error{"--robot-profile '" + o.robot_profile +
                          "': not a known robot model; known: " + psos::known_subclasses};
    }
  }
  bot_ = std::make_unique<psos::robot>(*stream_, clock_, cfg);
  return {};
}

}  // namespace

posix::result<std::unique_ptr<experiment::robot_link>> open_psos_link(const experiment::link_options& o, const psos_link_options& po) {
  auto link = std::make_unique<psos_link>(po);
  if (auto opened = link->open(o); !opened) return opened.error();
  if (auto connected = link->connect(); !connected) return connected.error();
  return std::unique_ptr<experiment::robot_link>(std::move(link));
}

}  // namespace rprime::host
