#include "rprime/host/progress.hpp"

#include <cstdio>
#include <cstdlib>

#include "rprime/posix/terminal.hpp"

namespace rprime::host {

bool progress_bar::stderr_is_terminal() {
  return posix::is_terminal(posix::std_stream::err) && std::getenv("CI") == nullptr;
}

progress_bar::progress_bar(std::string label, std::uint64_t total)
    : progress_bar(std::move(label), total, stderr_is_terminal()) {}

progress_bar::progress_bar(std::string label, std::uint64_t total, bool enabled)
    : label_(std::move(label)), total_(total == 0 ? 1 : total), enabled_(enabled) {}

progress_bar::~progress_bar() { finish(); }

void progress_bar::update(std::uint64_t done) {
  if (!enabled_) return;
  done_ = done < total_ ? done : total_;
  const auto now = std::chrono::steady_clock::now();
  if (drawn_ && done_ < total_ && now - last_ < std::chrono::milliseconds(100)) return;
  last_ = now;
  draw();
}

void progress_bar::draw() {
  constexpr int width = 30;
  const int filled = static_cast<int>(done_ * width / total_);
  std::fprintf(stderr, "\r%s [", label_.c_str());
  for (int i = 0; i < width; ++i) std::fputc(i < filled ? '#' : '.', stderr);
  std::fprintf(stderr, "] %3d%% %llu/%llu", static_cast<int>(done_ * 100 / total_),
               static_cast<unsigned long long>(done_), static_cast<unsigned long long>(total_));
  std::fflush(stderr);
  drawn_ = true;
}

void progress_bar::finish() {
  if (!enabled_ || !drawn_) return;
  std::fprintf(stderr, "\r\033[K");
  std::fflush(stderr);
  drawn_ = false;
}

}  // namespace rprime::host
