// Test fakes for every HAL interface. Each records what it was asked and
// returns what the test scripted. Host-only (uses std containers).
#pragma once

#include <array>
#include <cstring>
#include <deque>
#include <vector>

#include "rprime/core/action.hpp"
#include "rprime/hal/bump.hpp"
#include "rprime/hal/byte_stream.hpp"
#include "rprime/hal/can_port.hpp"
#include "rprime/hal/clock.hpp"
#include "rprime/hal/motor.hpp"
#include "rprime/hal/robot.hpp"
#include "rprime/hal/sonar.hpp"

namespace rprime::fakes {

// Time moves only when the test says so.
class manual_clock final : public hal::clock {
 public:
  explicit manual_clock(hal::millis start = 0) : now_(start) {}
  void advance(hal::millis ms) { now_ += ms; }
  void set(hal::millis t) { now_ = t; }

 private:
  hal::millis do_now_ms() const override { return now_; }
  hal::millis now_;
};

class fake_sonar final : public hal::sonar {
 public:
  explicit fake_sonar(std::uint8_t channels = core::sonar_count) : readings_(channels) {}
  void set(std::uint8_t ch, std::uint16_t mm, bool valid = true, hal::millis age = 0) {
    readings_.at(ch) = {mm, valid, age};
  }
  void set_all(std::uint16_t mm) {
    for (auto& r : readings_) r = {mm, true, 0};
  }
  core::status fail_with = core::status::ok;  // non-ok: every read returns it
  int reads = 0;

 private:
  std::uint8_t do_channel_count() const override { return static_cast<std::uint8_t>(readings_.size()); }
  core::result<hal::sonar_reading> do_read(std::uint8_t ch) override {
    ++reads;
    if (fail_with != core::status::ok) return fail_with;
    return readings_[ch];
  }
  std::vector<hal::sonar_reading> readings_;
};

class fake_bump final : public hal::bump {
 public:
  hal::bump_state state{};
  core::status fail_with = core::status::ok;

 private:
  core::result<hal::bump_state> do_read() override {
    if (fail_with != core::status::ok) return fail_with;
    return state;
  }
};

// Records every command in order. A stop is recorded as velocity {0, 0}
// with `stopped` set.
class fake_motor final : public hal::motor {
 public:
  struct command {
    hal::velocity cmd;
    bool stop;
  };
  std::vector<command> log;
  core::status reply = core::status::ok;

  [[nodiscard]] hal::velocity last() const { return log.empty() ? hal::velocity{} : log.back().cmd; }
  [[nodiscard]] std::size_t stops() const {
    std::size_t n = 0;
    for (const auto& c : log) n += c.stop ? 1 : 0;
    return n;
  }

 private:
  core::status do_set_velocity(hal::velocity cmd) override {
    log.push_back({cmd, false});
    return reply;
  }
  core::status do_stop() override {
    log.push_back({{}, true});
    return reply;
  }
};

// A hal::robot over the fakes above: poll() returns the scripted results
// of `polls` in order (then nothing new), flush() and close() are counted.
class fake_robot final : public hal::robot {
 public:
  explicit fake_robot(const hal::clock& c) : clock_(&c) {}
  fake_sonar sonar_ring;
  fake_bump contact;
  fake_motor drive;
  std::deque<hal::poll_result> polls;  // what the next poll() calls return
  bool up = true;                      // link_up()
  int flushes = 0;                     // flush() calls
  int closes = 0;                      // close() calls
  int polled = 0;                      // poll() calls

 private:
  hal::sonar& do_sonar() override { return sonar_ring; }
  hal::bump& do_bump() override { return contact; }
  hal::motor& do_motor() override { return drive; }
  const hal::clock& do_clock() const override { return *clock_; }
  hal::poll_result do_poll() override {
    ++polled;
    if (polls.empty()) return {};
    const hal::poll_result r = polls.front();
    polls.pop_front();
    return r;
  }
  bool do_link_up() const override { return up; }
  core::status do_flush(hal::millis) override {
    ++flushes;
    return core::status::ok;
  }
  core::status do_close(hal::millis) override {
    ++closes;
    return drive.stop();
  }
  const hal::clock* clock_;
};

// One end of an in-memory duplex pipe. Bytes written here appear in `sent`;
// bytes the test pushes into `incoming` are what read() returns.
class fake_byte_stream final : public hal::byte_stream {
 public:
  std::vector<std::uint8_t> sent;
  std::deque<std::uint8_t> incoming;
  bool closed = false;
  std::size_t write_capacity = static_cast<std::size_t>(-1);  // bytes accepted per write()
  std::size_t write_budget = static_cast<std::size_t>(-1);    // bytes accepted from now on, in all
  bool reopenable = false;  // reopen() succeeds (a new connection: closed cleared, nothing incoming)
  int reopens = 0;          // successful reopen() calls

  void push(const std::vector<std::uint8_t>& bytes) { incoming.insert(incoming.end(), bytes.begin(), bytes.end()); }

 private:
  core::status do_reopen() override {
    if (!reopenable) return core::status::unsupported;
    ++reopens;
    closed = false;
    incoming.clear();
    return core::status::ok;
  }
  core::result<std::size_t> do_write(const std::uint8_t* data, std::size_t n) override {
    if (closed) return core::status::link_down;
    std::size_t k = n < write_capacity ? n : write_capacity;
    k = k < write_budget ? k : write_budget;
    if (write_budget != static_cast<std::size_t>(-1)) write_budget -= k;
    sent.insert(sent.end(), data, data + k);
    return k;
  }
  core::result<std::size_t> do_read(std::uint8_t* buf, std::size_t n) override {
    if (closed && incoming.empty()) return core::status::link_down;
    std::size_t k = 0;
    while (k < n && !incoming.empty()) {
      buf[k++] = incoming.front();
      incoming.pop_front();
    }
    return k;
  }
};

class fake_can_port final : public hal::can_port {
 public:
  std::vector<hal::can_frame> sent;
  std::deque<hal::can_frame> incoming;
  core::status send_reply = core::status::ok;
  core::status poll_reply = core::status::ok;

 private:
  core::status do_send(const hal::can_frame& f) override {
    if (send_reply == core::status::ok) sent.push_back(f);
    return send_reply;
  }
  core::result<std::size_t> do_poll(core::ring<hal::can_frame>& rx, hal::millis) override {
    if (poll_reply != core::status::ok) return poll_reply;
    std::size_t n = 0;
    while (!incoming.empty() && !rx.full()) {
      rx.push(incoming.front());
      incoming.pop_front();
      ++n;
    }
    return n;
  }
};

}  // namespace rprime::fakes
