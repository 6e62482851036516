// Reading an enumerator back from the name its to_string() writes.
#pragma once

#include <initializer_list>
#include <string>

namespace rprime::experiment {

// The value among `values` whose to_string() (found by argument-dependent
// lookup) equals `s`, into `out`. Returns false (out unchanged) when none does.
template <typename Enum>
bool enum_from(const std::string& s, std::initializer_list<Enum> values, Enum& out) {
  for (const Enum v : values) {
    if (s == to_string(v)) {
      out = v;
      return true;
    }
  }
  return false;
}

}  // namespace rprime::experiment
