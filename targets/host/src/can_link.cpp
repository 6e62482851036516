#include "rprime/host/can_link.hpp"

#include <cstdio>
#include <memory>
#include <string>

#include "rprime/can/robot.hpp"
#include "rprime/can/socketcan_port.hpp"
#include "rprime/host/interrupt.hpp"
#include "rprime/posix/steady_clock.hpp"

namespace rprime::host {
namespace {

// Longest single wait for a sensor set: bounds how late a signal is seen.
constexpr hal::millis wait_slice_ms = 50;

std::string seconds(double s) {
  char b[32];
  std::snprintf(b, sizeof b, "%g s", s);
  return b;
}

class can_link final : public experiment::robot_link {
 public:
  explicit can_link(const can_link_options& co) : co_(co) {}
  ~can_link() override { close(); }
  can_link(const can_link&) = delete;  // owns a descriptor
  can_link& operator=(const can_link&) = delete;

  posix::result<void> open(const std::string& iface) {
    iface_ = iface;
    if (port_.open_as(can::node::controller, iface.c_str()) != core::status::ok) {
      return posix::error{std::string("--can ") + port_.error_message()};
    }
    link_ = std::make_unique<can::robot>(port_, clock_);
    return {};
  }

  posix::result<void> connect() {
    const hal::millis start = clock_.now_ms();
    const auto limit = static_cast<hal::millis>(co_.connect_timeout_s * 1000);
    while (!link_->link_up() && !experiment::interrupted() && hal::elapsed_ms(start, clock_.now_ms()) < limit) (void)link_->receive(20);
    if (link_->link_up()) {
      report("connected");
      return {};
    }
    const auto& rx = link_->stats().rx;
    return posix::error{
        "no CAN robot published a sensor set on " + iface_ + " within " + std::to_string(co_.connect_timeout_s) +
        " s (" + std::to_string(rx.frames) + " frames received, " + std::to_string(rx.rejected()) + " rejected, " +
        std::to_string(rx.incomplete) + " incomplete sets, " + std::to_string(rx.error_frames) + " error frames)"};
  }

  hal::sonar& sonar() override { return link_->sonar(); }
  hal::motor& motor() override { return link_->motor(); }
  hal::bump& bump() override { return link_->bump(); }
  const hal::clock& clock() const override { return clock_; }

  core::status next_period() override {
    hal::millis lost_at = clock_.now_ms();
    bool was_up = link_->link_up();
    for (;;) {
      // Ctrl-C, SIGTERM, SIGHUP: return at once (the caller stops the robot
      // and closes the link); the wait below is one short slice.
      if (experiment::interrupted()) return core::status::link_down;
      const core::result<std::uint8_t> c = link_->wait_sensors(wait_slice_ms);
      periodic();
      if (c.ok()) {
        if (!was_up) report("robot back");
        return core::status::ok;
      }
      if (c.error() == core::status::bus_error || c.error() == core::status::io_error) report(port_.error_message());
      if (was_up && !link_->link_up()) {
        report("LINK LOST (no sensor set for 300 ms): stop sent, waiting for the robot");
        was_up = false;
        lost_at = clock_.now_ms();
      }
      if (!link_->link_up() &&
          hal::elapsed_ms(lost_at, clock_.now_ms()) >= static_cast<hal::millis>(co_.reconnect_s * 1000)) {
        report(("gave up waiting for the robot after " + seconds(co_.reconnect_s) + " (--give-up)").c_str());
        return core::status::link_down;
      }
    }
  }

  void close() override {
    if (closed_ || !link_) return;
    closed_ = true;
    (void)link_->close(0);  // a stop frame, reason shutdown
    report("closed");
    port_.close();
  }

  std::string describe() const override { return "CAN robot on " + iface_ + " (hal/can/rprime.dbc)"; }

 private:
  void periodic() {
    if (co_.stats_every_s > 0 &&
        hal::elapsed_ms(last_report_ms_, clock_.now_ms()) >= static_cast<hal::millis>(co_.stats_every_s * 1000)) {
      report(nullptr);
    }
  }

  // One status line: link state, sensor-set rate since the last line, error counters.
  void report(const char* event) {
    const hal::millis now = clock_.now_ms();
    const can::link_stats& s = link_->stats();
    const hal::millis span = hal::elapsed_ms(last_report_ms_, now);
    const double rate = span > 0 ? 1000.0 * (s.sensor_sets - last_sets_) / span : 0.0;
    std::fprintf(stderr,
                 "[can %s] %s | sensor sets %.1f/s (%u total) | rx wrong DLC %u, unknown id %u, bad value %u, "
                 "stale %u, incomplete %u, error frames %u (bus-off %u) | losses %u, motor frames %u, tx failures %u\n",
                 iface_.c_str(), event != nullptr ? event : (link_->link_up() ? "up" : "down"), rate, s.sensor_sets,
                 s.rx.wrong_dlc, s.rx.unknown_id, s.rx.bad_value, s.rx.stale, s.rx.incomplete, s.rx.error_frames,
                 s.rx.bus_off, s.link_losses, s.motor_frames, s.tx_failures);
    last_report_ms_ = now;
    last_sets_ = s.sensor_sets;
  }

  can_link_options co_;
  posix::steady_clock clock_;
  can::socketcan_port port_;
  std::unique_ptr<can::robot> link_;
  std::string iface_;
  bool closed_ = false;
  hal::millis last_report_ms_ = 0;
  std::uint32_t last_sets_ = 0;
};

}  // namespace

posix::result<std::unique_ptr<experiment::robot_link>> open_can_link(const experiment::link_options& o, const can_link_options& co) {
  auto link = std::make_unique<can_link>(co);
  if (auto opened = link->open(o.can); !opened) return opened.error();
  if (auto connected = link->connect(); !connected) return connected.error();
  return std::unique_ptr<experiment::robot_link>(std::move(link));
}

}  // namespace rprime::host
