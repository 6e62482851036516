// A fixed-capacity FIFO ring. The capacity is in the type (fixed_ring<T,N>)
// and is a power of two, so an index wraps with a mask (no divide: `%` by a
// run-time value is a libgcc call on armv6-m). APIs take the
// capacity-erased base ring<T>& (pw::Vector / etl::ivector style), so code
// is compiled once for every N. No heap. Not thread- or ISR-safe: one
// producer and one consumer in the same context.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace rprime::core {

template <typename T>
// The capacity-erased FIFO (see above); own a fixed_ring<T, N>, pass ring<T>&.
class ring {
 public:
  ring(const ring&) = delete;
  ring& operator=(const ring&) = delete;

  // Elements held.
  [[nodiscard]] std::size_t size() const { return count_; }
  // Most elements it can hold.
  [[nodiscard]] std::size_t capacity() const { return mask_ + 1; }
  // size() == 0.
  [[nodiscard]] bool empty() const { return count_ == 0; }
  // size() == capacity().
  [[nodiscard]] bool full() const { return count_ == mask_ + 1; }

  // Appends v. Returns false (and drops v) when full.
  bool push(const T& v) {
    if (full()) return false;
    data_[(head_ + count_) & mask_] = v;
    ++count_;
    return true;
  }
  // Removes the oldest element into out. Returns false when empty.
  bool pop(T& out) {
    if (empty()) return false;
    out = data_[head_];
    head_ = (head_ + 1) & mask_;
    --count_;
    return true;
  }
  // i-th oldest element; pre: i < size().
  [[nodiscard]] const T& operator[](std::size_t i) const { return data_[(head_ + i) & mask_]; }
  // Drops every element.
  void clear() { head_ = count_ = 0; }

 protected:
  // Over caller storage data[0, capacity). pre: capacity is a power of two
  // (fixed_ring checks it at compile time).
  ring(T* data, std::size_t capacity) : data_(data), mask_(capacity - 1) {}
  ~ring() = default;

 private:
  T* data_;
  std::size_t mask_;  // capacity - 1: an index modulo the capacity is index & mask_
  std::size_t head_ = 0;
  std::size_t count_ = 0;
};

namespace detail {
template <typename T, std::size_t N>
struct ring_storage {
  std::array<T, N> storage_{};
};
}  // namespace detail

template <typename T, std::size_t N>
// A ring<T> with its storage for N elements inside the object.
class fixed_ring : private detail::ring_storage<T, N>, public ring<T> {  // storage built first
  static_assert(N > 0 && (N & (N - 1)) == 0, "a ring's capacity is a power of two (indices wrap by mask)");

 public:
  fixed_ring() : ring<T>(this->storage_.data(), N) {}
  fixed_ring(const fixed_ring&) = delete;  // would alias storage
  fixed_ring& operator=(const fixed_ring&) = delete;
  ~fixed_ring() = default;
};

}  // namespace rprime::core
