// rprime::core::panic is declared by rprime/core/status.hpp and defined by each
// program (docs/PORTING.md): it is called on a broken precondition (a bug)
// and must not return. On the Rover: stop the wheels first, then report and
// abort (firmware would reset instead).
#include <cstdio>
#include <cstdlib>

#include "my_robot/panic_hook.hpp"
#include "rprime/core/status.hpp"

namespace my_robot {
rover* panic_rover = nullptr;
}

[[noreturn]] void rprime::core::panic(const char* reason) {
  if (my_robot::panic_rover != nullptr) my_robot::panic_rover->set_wheel_speeds(0, 0);
  std::fprintf(stderr, "my_robot: rprime panic: %s\n", reason != nullptr ? reason : "(no reason)");
  std::abort();
}
