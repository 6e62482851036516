// Internal: strict TOML access with source positions for error messages.
#pragma once

#include <toml++/toml.h>

#include <cstdint>
#include <initializer_list>
#include <new>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

#include "rprime/sim/geometry.hpp"
#include "rprime/sim/loader.hpp"
#include "rprime/sim/sonar_model.hpp"

namespace rprime::sim::detail {

// Thrown inside the loaders only; converted to load_error at the boundary.
struct file_problem : std::runtime_error {
  file_problem(std::uint32_t l, std::uint32_t c, const std::string& m) : std::runtime_error(m), line(l), column(c) {}
  std::uint32_t line;
  std::uint32_t column;
};

[[noreturn]] void fail(const toml::source_region& where, const std::string& message);

// Rejects keys not in `allowed`; `where` names the table in the message.
void only_keys(const toml::table& t, std::initializer_list<std::string_view> allowed, std::string_view where);

double number(const toml::node& n, const std::string& what);
std::optional<double> opt_number(const toml::table& t, std::string_view key, const std::string& what);
double need_number(const toml::table& t, std::string_view key, const std::string& what);
std::optional<bool> opt_bool(const toml::table& t, std::string_view key, const std::string& what);
std::optional<std::string> opt_string(const toml::table& t, std::string_view key, const std::string& what);
const toml::table* opt_table(const toml::table& t, std::string_view key, const std::string& what);
// An array of tables ([[key]]); nullptr when absent.
const toml::array* opt_table_array(const toml::table& t, std::string_view key);
vec2 point(const toml::node& n, const std::string& what);
std::optional<vec2> opt_point(const toml::table& t, std::string_view key, const std::string& what);
vec2 need_point(const toml::table& t, std::string_view key, const std::string& what);
// An integer in [lo, hi].
std::optional<std::int64_t> opt_int(const toml::table& t, std::string_view key, const std::string& what,
                                    std::int64_t lo, std::int64_t hi);

// Reads a [sonar] table into overrides, checking each value's range.
sonar_overrides read_sonar(const toml::table& t, const std::string& where);

// Reads a whole regular file of at most `max_bytes`, or fails naming the
// file and why ("no such file", "not a regular file", "too large",
// "cannot open the file", "read error").
load_result<std::string> slurp(const std::filesystem::path& path, std::uintmax_t max_bytes);

// Runs `body` and turns parse errors, file_problems and other exceptions
// into load_error. std::bad_alloc is not a fault of the file: it goes on to
// the program's entry point, which reports "out of memory".
template <typename T, typename F>
load_result<T> guarded(std::string_view source, F&& body) {
  try {
    return body();
  } catch (const toml::parse_error& e) {
    return load_error{std::string(source), e.source().begin.line, e.source().begin.column,
                      std::string(e.description())};
  } catch (const file_problem& e) {
    return load_error{std::string(source), e.line, e.column, e.what()};
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& e) {
    return load_error{std::string(source), 0, 0, e.what()};
  }
}

}  // namespace rprime::sim::detail
