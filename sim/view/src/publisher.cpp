#include "rprime/view/publisher.hpp"

#include <thread>

namespace rprime::view {

bool publisher::try_publish(const snapshot& s) {
  if (busy_.test_and_set(std::memory_order_acquire)) {
    dropped_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  const std::uint64_t seq = seq_.load(std::memory_order_relaxed) + 1;
  slot_ = s;
  slot_.seq = seq;
  seq_.store(seq, std::memory_order_release);
  busy_.clear(std::memory_order_release);
  return true;
}

void publisher::lock() const {
  while (busy_.test_and_set(std::memory_order_acquire)) std::this_thread::yield();
}

bool publisher::read(snapshot& out, std::uint64_t after) const {
  if (seq_.load(std::memory_order_acquire) <= after) return false;
  lock();
  const bool newer = slot_.seq > after;
  if (newer) out = slot_;
  unlock();
  return newer;
}

}  // namespace rprime::view
