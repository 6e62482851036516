// my_robot: rprime's R' controller driving the (simulated) Rover R7.
//
//   my_robot [TEACH [LEARN [EVAL [SEED]]]]     defaults: 2000 6000 2000 1
//
// One control period = one loop tick + 100 ms of rover time. As in the
// paper: TEACH periods driven by a teacher (a reactive rule standing in for
// the paper's keyboard operator) while the agent learns from them, then
// LEARN periods of epsilon-greedy R', then EVAL greedy periods. Prints per
// 1000-period window the periods spent in the collision state, the
// distance driven and rho. Exit status: 0; 1 if the
// HAL reported a failure (a porting bug); 2 on bad arguments.
#include <cerrno>
#include <cinttypes>
#include <cstdio>
#include <cstdlib>

#include "my_robot/panic_hook.hpp"
#include "my_robot/rover.hpp"
#include "my_robot/rover_hal.hpp"
#include "rprime/control/loop.hpp"
#include "rprime/core/controller.hpp"
#include "rprime/version.hpp"

namespace {

constexpr std::uint32_t period_ms = 100;

bool parse(const char* text, std::uint32_t lo, std::uint32_t hi, std::uint32_t& out) {
  char* end = nullptr;
  errno = 0;
  const unsigned long long v = std::strtoull(text, &end, 10);
  if (errno != 0 || end == text || *end != '\0' || text[0] == '-' || v < lo || v > hi) return false;
  out = static_cast<std::uint32_t>(v);
  return true;
}

rprime::core::paper_controller g_controller;  // the table: 65 x 4 q16, static storage

// The teacher: back off on contact; when something is within 700 mm ahead,
// turn toward the more open side and keep turning that way until the front
// is clear (no dithering between left and right); else drive forward.
struct teacher_state {
  rprime::action turn = rprime::action::forward;  // forward: not turning
};

rprime::action teacher(void* ctx, const rprime::observation& obs) {
  auto& t = *static_cast<teacher_state*>(ctx);
  if (obs.bump) {
    t.turn = rprime::action::forward;
    return rprime::action::backward;
  }
  std::uint16_t front = 5000;
  for (unsigned i = 1; i <= 5; ++i) {
    if ((obs.valid_mask & (1u << i)) != 0 && obs.range_mm[i] < front) front = obs.range_mm[i];
  }
  if (front >= 700) {
    t.turn = rprime::action::forward;
    return rprime::action::forward;
  }
  if (t.turn == rprime::action::forward) {
    t.turn = obs.range_mm[0] > obs.range_mm[6] ? rprime::action::spin_left : rprime::action::spin_right;
  }
  return t.turn;
}

enum class phase { teach, learn, eval };
const char* name(phase p) { return p == phase::teach ? "teach" : p == phase::learn ? "learn" : "eval"; }

}  // namespace

int main(int argc, char** argv) {
  std::uint32_t teach_steps = 2000, learn_steps = 6000, eval_steps = 2000, seed = 1;
  if (argc > 5 || (argc > 1 && !parse(argv[1], 0, 10'000'000, teach_steps)) ||
      (argc > 2 && !parse(argv[2], 0, 10'000'000, learn_steps)) ||
      (argc > 3 && !parse(argv[3], 0, 10'000'000, eval_steps)) ||
      (argc > 4 && !parse(argv[4], 0, 0xFFFFFFFFu, seed))) {
    std::fprintf(stderr, "usage: my_robot [TEACH [LEARN [EVAL [SEED]]]]  (periods 0..10000000 each)\n");
    return 2;
  }

  my_robot::rover rover;
  // cppcheck-suppress danglingLifetime ; rover outlives every panic(): the loop runs inside main()
  my_robot::panic_rover = &rover;
  my_robot::rover_clock clock(rover);
  my_robot::rover_sonar sonar(rover);
  my_robot::rover_bump bump(rover);
  my_robot::rover_motor motor(rover);

  rprime::core::agent_config cfg;  // the paper's R' settings
  cfg.seed = seed;
  if (const rprime::status s = g_controller.configure(cfg); s != rprime::status::ok) {
    std::fprintf(stderr, "my_robot: bad agent configuration: %s\n", rprime::to_string(s));
    return 2;
  }
  rprime::control::loop<rprime::core::paper_controller> loop(g_controller, sonar, bump, motor, clock);

  std::printf("my_robot: rprime %s on the Rover R7, seed %" PRIu32 ", %" PRIu32 " teacher + %" PRIu32
              " learning + %" PRIu32 " greedy periods of %" PRIu32 " ms\n",
              rprime::version.text, seed, teach_steps, learn_steps, eval_steps, period_ms);
  std::printf("%-6s %10s %12s %11s %9s\n", "phase", "periods", "bump-periods", "driven-m", "rho");

  teacher_state teach;
  rover.advance(200);  // let the ring complete a first sweep
  const std::uint32_t total = teach_steps + learn_steps + eval_steps;
  std::uint32_t window_bumps = 0, window_len = 0, eval_bumps = 0;
  double window_start_mm = rover.odometer_mm();
  for (std::uint32_t i = 0; i < total; ++i) {
    const phase p = i < teach_steps ? phase::teach : i < teach_steps + learn_steps ? phase::learn : phase::eval;
    // Failures are handled by the loop and counted in loop.counters().
    (void)(p == phase::teach ? loop.tick_teach(teacher, &teach)
           : p == phase::learn ? loop.tick_learn()
                               : loop.tick_eval());
    rover.advance(period_ms);
    if (loop.last().stepped && loop.last().step.bump) {
      ++window_bumps;
      if (p == phase::eval) ++eval_bumps;
    }
    ++window_len;
    const bool phase_end = i + 1 == teach_steps || i + 1 == teach_steps + learn_steps || i + 1 == total;
    if (window_len == 1000 || phase_end) {
      std::printf("%-6s %4" PRIu32 "-%-5" PRIu32 " %12" PRIu32 " %11.1f %9.2f\n", name(p),
                  i + 2 - window_len, i + 1, window_bumps, (rover.odometer_mm() - window_start_mm) / 1000.0,
                  g_controller.rho_double());
      window_bumps = window_len = 0;
      window_start_mm = rover.odometer_mm();
    }
  }
  const bool stopped = motor.stop() == rprime::status::ok;
  if (!stopped) std::fprintf(stderr, "my_robot: the motor did not stop\n");

  const auto& c = loop.counters();
  std::printf("greedy: %" PRIu32 " bump periods in %" PRIu32 " (%.1f per 1000)\n", eval_bumps, eval_steps,
              eval_steps == 0 ? 0.0 : 1000.0 * eval_bumps / eval_steps);
  std::printf("loop: %" PRIu32 " ticks, %" PRIu32 " steps, %" PRIu32 " read failures, %" PRIu32
              " drive failures, %" PRIu32 " stale, %" PRIu32 " invalid readings\n",
              c.ticks, c.steps, c.read_failures, c.drive_failures, c.stale_readings, c.invalid_readings);
  return (stopped && c.read_failures == 0 && c.drive_failures == 0 && c.steps == total) ? 0 : 1;
}
