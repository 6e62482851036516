// Host definition of rprime::core::panic: reason to stderr, then abort().
#include <cstdio>
#include <cstdlib>

#include "rprime/core/status.hpp"

namespace rprime::core {

[[noreturn]] void panic(const char* reason) {
  std::fprintf(stderr, "rprime panic: %s\n", reason != nullptr ? reason : "(no reason)");
  std::abort();
}

}  // namespace rprime::core
