// Error codes and result<T>, shared by core/, hal/ and everything above.
// Freestanding: no exceptions, no heap. Errors are values (Pigweed Status,
// Zephyr 0/-errno); broken preconditions go to rprime::core::panic() instead.
#pragma once

#include <cstdint>

namespace rprime::core {

// The outcome of an operation. ok is 0; every other value is an error.
enum class [[nodiscard]] status : std::uint8_t {
  ok = 0,
  timeout,           // nothing arrived before the deadline
  would_block,       // non-blocking call: try again later
  out_of_range,      // an index or value outside its documented range
  invalid_argument,  // a malformed or inconsistent argument/configuration
  link_down,         // the peer is not talking (no SIP / no sensor frames)
  bus_error,         // CAN error frame, bus-off, framing error
  io_error,          // an OS call failed (errno is reported by the caller)
  not_found,         // e.g. no such device or CAN interface
  corrupt,           // checksum / CRC mismatch
  truncated,         // input shorter than its header says
  mismatch,          // valid data that does not fit this build/configuration
  unsupported,       // a feature the backend does not have
};

// Human-readable name of a status, for logs. Never returns nullptr.
constexpr const char* to_string(status s) {
  switch (s) {
    case status::ok: return "ok";
    case status::timeout: return "timeout";
    case status::would_block: return "would block";
    case status::out_of_range: return "out of range";
    case status::invalid_argument: return "invalid argument";
    case status::link_down: return "link down";
    case status::bus_error: return "bus error";
    case status::io_error: return "I/O error";
    case status::not_found: return "not found";
    case status::corrupt: return "corrupt";
    case status::truncated: return "truncated";
    case status::mismatch: return "mismatch";
    case status::unsupported: return "unsupported";
  }
  return "unknown status";
}

// A value or an error status. T must be default-constructible and cheap to
// copy (it is stored inline). value() on an error is a precondition violation.
template <typename T>
class [[nodiscard]] result {
 public:
  constexpr result(T v) : value_(v), status_(status::ok) {}  // NOLINT: implicit by design
  constexpr result(status s) : value_{}, status_(s) {}       // NOLINT: implicit by design
  // true when a value is held.
  [[nodiscard]] constexpr bool ok() const { return status_ == status::ok; }
  // The status: status::ok when a value is held, else the error.
  [[nodiscard]] constexpr status error() const { return status_; }
  [[nodiscard]] constexpr const T& value() const { return value_; }  // pre: ok()
  // The value, or `fallback` on an error.
  [[nodiscard]] constexpr T value_or(T fallback) const { return ok() ? value_ : fallback; }

 private:
  T value_;
  status status_;
};

// Called on a broken precondition (a bug, not bad input). Each target
// defines it: the host prints and aborts, the firmware stops the motors and
// resets. It never returns.
[[noreturn]] void panic(const char* reason);

}  // namespace rprime::core
