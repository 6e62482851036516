#include "rprime/host/teleop.hpp"

#include <chrono>
#include <cstdio>
#include <memory>
#include <thread>

#include "rprime/host/cli.hpp"
#include "rprime/host/interrupt.hpp"
#include "rprime/experiment/metrics.hpp"
#include "rprime/host/policy_file.hpp"
#include "rprime/experiment/phase_runner.hpp"
#include "rprime/posix/terminal.hpp"

namespace rprime::host {
namespace {

// Reads whatever keys are waiting, waiting at most timeout_ms.
char poll_keys(int timeout_ms) {
  char buf[64];
  const std::size_t n = posix::read_keys(buf, sizeof buf, timeout_ms);
  return n > 0 ? decode_keys(buf, n) : '\0';
}

// The person at the keyboard as the teacher. Paces the session in real
// time: each next() waits out the rest of the control period.
class keyboard_teacher final : public experiment::action_source {
 public:
  keyboard_teacher(experiment::robot_link& link, std::chrono::milliseconds period) : link_(&link), period_(period) {}

  core::action next(const core::observation& obs) override {
    const auto deadline = last_ + period_;
    for (;;) {
      const auto now = std::chrono::steady_clock::now();
      const int wait = paused_ ? 100
                               : static_cast<int>(std::chrono::duration_cast<std::chrono::milliseconds>(
                                                      deadline - now).count());
      const char k = poll_keys(wait > 0 ? wait : 0);
      apply(k);
      if (quit_ || experiment::interrupted()) break;
      if (paused_) {
        (void)link_->motor().stop();
        continue;
      }
      if (std::chrono::steady_clock::now() >= deadline) break;
    }
    last_ = std::chrono::steady_clock::now();
    draw(obs);
    return current_;
  }
  [[nodiscard]] bool finished() const override { return quit_ || experiment::interrupted(); }

 private:
  void apply(char k) {
    switch (k) {
      case 'f': current_ = core::action::forward; paused_ = false; break;
      case 'l': current_ = core::action::spin_left; paused_ = false; break;
      case 'r': current_ = core::action::spin_right; paused_ = false; break;
      case 'b': current_ = core::action::backward; paused_ = false; break;
      case 'p': paused_ = true; break;
      case 'q': quit_ = true; break;
      default: break;
    }
  }
  void draw(const core::observation& obs) {
    ++steps_;
    bumps_ += obs.bump ? 1 : 0;
    std::fprintf(stderr, "\r\033[Kstep %llu  %-10s  sonar", static_cast<unsigned long long>(steps_), to_string(current_));
    for (int i = 0; i < core::sonar_count; ++i) {
      if ((obs.valid_mask >> i) & 1u) {
        std::fprintf(stderr, " %4u", obs.range_mm[i]);
      } else {
        std::fprintf(stderr, "    -");
      }
    }
    std::fprintf(stderr, "  %s  bumps %llu", obs.bump ? "BUMP" : "    ", static_cast<unsigned long long>(bumps_));
    std::fflush(stderr);
  }

  experiment::robot_link* link_;
  std::chrono::milliseconds period_;
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
  core::action current_ = core::action::forward;
  bool paused_ = true;  // start stopped until the person presses a drive key
  bool quit_ = false;
  std::uint64_t steps_ = 0;
  std::uint64_t bumps_ = 0;
};

}  // namespace

char decode_keys(const char* buf, std::size_t n) {
  char last = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const char c = buf[i];
    if (c == '\033' && i + 2 < n && buf[i + 1] == '[') {
      switch (buf[i + 2]) {
        case 'A': last = 'f'; break;
        case 'B': last = 'b'; break;
        case 'C': last = 'r'; break;
        case 'D': last = 'l'; break;
        default: break;
      }
      i += 2;
      continue;
    }
    switch (c) {
      case 'w': case 'W': last = 'f'; break;
      case 's': case 'S': last = 'b'; break;
      case 'a': case 'A': last = 'l'; break;
      case 'd': case 'D': last = 'r'; break;
      case ' ': last = 'p'; break;
      case 'q': case 'Q': case 3: case 4: last = 'q'; break;  // also Ctrl-C / Ctrl-D bytes
      default: break;
    }
  }
  return last;
}

int run_teleop(const teleop_opts& o, std::ostream& out, std::ostream& err) {
  if (!posix::is_terminal(posix::std_stream::in)) {
    err << "rprime: error: teleop reads the keyboard: run it in a terminal (stdin is not a tty)\n";
    return exit_usage;
  }
  auto ctrl = std::make_unique<experiment::runtime_controller>(o.encoder);
  if (ctrl->configure(o.agent) != core::status::ok || ctrl->configure_bands(o.bands) != core::status::ok) {
    err << "rprime: error: configuration refused by the controller\n";
    return exit_usage;
  }
  if (!o.resume.empty()) {
    const auto s = load_policy(o.resume, *ctrl);
    if (!s) {
      err << "rprime: error: --resume " << s.error().message << "\n";
      return exit_usage;
    }
  }
  auto opened = open_robot_link(o.link);
  if (!opened) {
    err << "rprime: error: " << opened.error().message << "\n";
    return exit_usage;
  }
  const std::unique_ptr<experiment::robot_link> link = std::move(opened).value();
  out << "rprime teleop: " << link->describe() << "\n"
      << "  w/up forward, a/left spin left, d/right spin right, s/down backward, space pause, q quit\n"
      << "  paused: press a drive key to start\n";
  out.flush();
  experiment::metrics_recorder metrics;
  experiment::phase_result r;
  {
    posix::raw_keyboard term;
    if (!term.ok()) {
      err << "rprime: error: cannot put the terminal in raw mode\n";
      return exit_failure;
    }
    keyboard_teacher kb(*link, std::chrono::milliseconds(100));
    experiment::phase_runner s(*link, *ctrl);
    r = s.run(experiment::phase::teacher, o.steps, &metrics, &kb);
    s.stop_robot();
    link->close();
    std::fprintf(stderr, "\n");
  }
  metrics.finish();
  const experiment::phase_counts& t = metrics.totals(experiment::phase::teacher);
  out << "  " << t.steps << " teacher steps, " << t.collisions << " collision steps (" << t.contacts
      << " contacts)\n";
  const auto fs = save_policy(o.save, *ctrl);
  if (!fs) {
    err << "rprime: " << fs.error().message << "\n";
    return exit_failure;
  }
  out << "  saved table: " << o.save << " (continue with: rprime train --resume " << o.save << ")\n";
  if (r.reason == experiment::phase_end::link_down) {
    err << "rprime: stopped: " << r.message << "\n";
    return exit_failure;
  }
  return experiment::interrupted() ? interrupted_exit_code() : exit_ok;
}

}  // namespace rprime::host
