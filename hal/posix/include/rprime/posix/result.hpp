// The outcome of a host, simulator or embedded-Linux operation: a value, or
// an error whose message is ready to print. The one error shape above
// core/ (core/ keeps its freestanding status and core::result<T>, which
// carry a code and no text). It lives in the posix library because that is
// the lowest library every non-freestanding program links (rprime,
// rprime-sim, rprime-linux, and the simulator's own library), and it has no
// OS dependency of its own.
#pragma once

#include <concepts>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>

namespace rprime::posix {

/// Why an operation failed.
struct error {
  std::string message;  ///< what failed and why, naming the file or option: ready to print
};

/// An error type for result: posix::error, or a type that adds detail
/// (a fault code, a position) to a printable `message`.
template <typename E>
concept error_type = requires(const E& e) {
  { e.message } -> std::convertible_to<const std::string&>;
};

/// A value of type T, or an error E. T = void: success carries nothing.
/// Reading value() of an error, or error() of a value, is a precondition
/// violation (std::bad_variant_access / UB on the optional).
template <typename T, error_type E = error>
class [[nodiscard]] result {
 public:
  result(T v) : v_(std::in_place_index<0>, std::move(v)) {}  // NOLINT(google-explicit-constructor): implicit by design
  result(E e) : v_(std::in_place_index<1>, std::move(e)) {}  // NOLINT(google-explicit-constructor): implicit by design
  /// An error of a related type (e.g. a posix::file_error passed on as a posix::error).
  template <error_type E2>
  requires(!std::same_as<E2, E> && std::convertible_to<const E2&, E>)
      result(const result<T, E2>& other)  // NOLINT(google-explicit-constructor): implicit by design
      : v_(other.ok() ? decltype(v_)(std::in_place_index<0>, other.value())
                      : decltype(v_)(std::in_place_index<1>, E(other.error()))) {}

  /// true when a value is held.
  [[nodiscard]] bool ok() const { return v_.index() == 0; }
  /// ok().
  explicit operator bool() const { return ok(); }
  /// The value. pre: ok().
  [[nodiscard]] const T& value() const& { return std::get<0>(v_); }
  /// The value, to change in place. pre: ok().
  [[nodiscard]] T& value() & { return std::get<0>(v_); }
  /// The value, moved out. pre: ok().
  [[nodiscard]] T&& value() && { return std::get<0>(std::move(v_)); }
  /// The error. pre: !ok().
  [[nodiscard]] const E& error() const { return std::get<1>(v_); }

 private:
  std::variant<T, E> v_;
};

/// Success or an error E.
template <error_type E>
class [[nodiscard]] result<void, E> {
 public:
  /// Success.
  result() = default;
  result(E e) : e_(std::move(e)) {}  // NOLINT(google-explicit-constructor): implicit by design
  /// An error of a related type (e.g. a posix::file_error passed on as a posix::error).
  template <error_type E2>
  requires(!std::same_as<E2, E> && std::convertible_to<const E2&, E>)
      result(const result<void, E2>& other)  // NOLINT(google-explicit-constructor): implicit by design
  {
    if (!other.ok()) e_.emplace(other.error());
  }

  /// true on success.
  [[nodiscard]] bool ok() const { return !e_.has_value(); }
  /// ok().
  explicit operator bool() const { return ok(); }
  /// The error. pre: !ok().
  [[nodiscard]] const E& error() const { return e_.value(); }

 private:
  std::optional<E> e_;
};

}  // namespace rprime::posix
