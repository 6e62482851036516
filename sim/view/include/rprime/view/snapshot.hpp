// One frame of the live view: everything the page draws for one instant,
// in a fixed-size value (no heap), so the stepping thread can fill it and
// hand it to the publisher without allocating. Units: mm, degrees, ms.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "rprime/sim/robot.hpp"

namespace rprime::view {

// Most people a snapshot carries (the rest are not drawn).
inline constexpr std::size_t max_people = 16;
// Collision counts of the most recent completed windows kept for the chart.
inline constexpr std::size_t chart_windows = 48;

// A short text in a fixed buffer (NUL-terminated, truncated to fit).
template <std::size_t N>
struct fixed_text {
  std::array<char, N> chars{};  // the characters, NUL-terminated
  // Copies `s`, cut to N - 1 characters.
  void set(std::string_view s) {
    const std::size_t n = s.size() < N - 1 ? s.size() : N - 1;
    for (std::size_t i = 0; i < n; ++i) chars[i] = s[i];
    chars[n] = '\0';
  }
  // The text.
  [[nodiscard]] std::string_view view() const { return {chars.data()}; }
};

// A person: centre and radius, mm.
struct person {
  float x_mm = 0.0F;  // centre x
  float y_mm = 0.0F;  // centre y
  float radius_mm = 0.0F;  // radius
};

// Who drives the simulated robot, when it is a client on a link (rprime-sim).
struct link_info {
  bool present = false;       // false: an in-process run (no link)
  fixed_text<16> state;       // "waiting" (no session) or "open"
  fixed_text<64> client;      // the peer, e.g. "tcp 127.0.0.1:50412", or "pty /dev/pts/3"
  double sips_per_s = 0.0;    // SIPs sent per second, over the last second
  std::uint32_t sips = 0;     // SIPs sent so far
  std::uint32_t commands = 0; // motion commands received so far
  double cmd_v_mm_s = 0.0;    // the velocity the client commanded, mm/s
  double cmd_omega_deg_s = 0.0;  // and its turn rate, deg/s
};

// The frame. `seq` is set by the publisher; every other field by the writer.
struct snapshot {
  std::uint64_t seq = 0;        // publisher's count of accepted frames, from 1
  fixed_text<16> source;        // "train", "run", "eval" or "sim"
  fixed_text<16> phase;         // "teacher", "learn", "eval", "run" or "serve"
  std::uint64_t step = 0;       // control steps so far (all phases)
  std::uint64_t time_ms = 0;    // simulated time since reset
  double wall_s = 0.0;          // real time since the program started
  // The robot after the step.
  double x_mm = 0.0, y_mm = 0.0, theta_deg = 0.0;  // pose (theta CCW from +x)
  float radius_mm = 220.0F;    // body circle
  bool bump = false;           // in contact now
  // The sonar readings the controller (or the client) got this step.
  std::uint8_t sonar_count = 0;  // discs in use
  std::array<std::uint16_t, sim::max_sonars> range_mm{};  // per disc
  std::uint16_t valid_mask = 0;  // bit i: disc i had an echo
  std::array<std::uint16_t, 3> bands_mm{450, 900, 1675};  // fuzzy class boundaries (nearest|near|far|farthest)
  // The people now.
  std::uint8_t people_count = 0;  // entries used in `people`
  std::array<person, max_people> people{};  // first people_count
  // Learning (in-process runs; has_agent false for rprime-sim).
  bool has_agent = false;        // the fields below mean something
  std::uint64_t collisions = 0;  // collision steps so far
  bool has_rho = false;          // rho means something (R, R', DiffQ)
  double rho = 0.0;              // average reward
  std::uint16_t state = 0;       // encoded state id
  fixed_text<48> state_text;     // e.g. "L=near F=far R=farthest" or "bump"
  double phi = 0.0;              // certainty of the state, [0, 1]
  fixed_text<16> action;         // "forward", "spin_right", "spin_left", "backward"
  double reward = 0.0;           // immediate reward of the step
  // The chart: collision steps per window of `window_steps` steps.
  std::uint32_t window_steps = 500;  // window length, steps
  std::uint32_t window_collisions = 0;  // in the window in progress
  std::uint8_t chart_count = 0;      // completed windows kept (oldest first)
  std::array<std::uint32_t, chart_windows> chart{};  // first chart_count
  // A client on a link (rprime-sim).
  link_info link;
};

}  // namespace rprime::view
