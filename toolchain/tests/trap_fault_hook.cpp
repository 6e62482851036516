// A CPU fault runs rprime_target_on_fault (the firmware's motor stop)
// before the handler reports and exits with status 254: this program's hook
// says so on the console, then it faults.
#include "rprime/cortex_m/runtime.hpp"
#include "rprime/cortex_m/semihosting.hpp"

extern "C" void rprime_target_on_fault() { rprime::cortex_m::semihosting::write0("fault hook: motors stopped\n"); }

int main() { __builtin_trap(); }
