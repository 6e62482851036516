// A one-line progress bar on stderr, drawn only when stderr is a terminal
// (and $CI is unset); otherwise every call is a no-op. Not thread-safe:
// call from one thread.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

namespace rprime::host {

// A one-line progress bar on stderr (drawn only on a terminal).
class progress_bar {
 public:
  // `total` units of work labelled `label`. enabled: force on/off; the
  // default decides by isatty(stderr).
  progress_bar(std::string label, std::uint64_t total);
  // The same, forced on or off.
  progress_bar(std::string label, std::uint64_t total, bool enabled);
  ~progress_bar();
  progress_bar(const progress_bar&) = delete;
  progress_bar& operator=(const progress_bar&) = delete;

  // Sets the amount done (clamped to total); redraws at most ~10 times/s.
  void update(std::uint64_t done);
  // Erases the bar line.
  void finish();

  // true when the bar is drawn.
  [[nodiscard]] bool enabled() const { return enabled_; }
  // true when stderr is an interactive terminal and $CI is not set.
  static bool stderr_is_terminal();

 private:
  void draw();
  std::string label_;
  std::uint64_t total_;
  std::uint64_t done_ = 0;
  bool enabled_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point last_{};
};

}  // namespace rprime::host
