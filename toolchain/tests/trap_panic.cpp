// rprime::core::panic on the target must fail the run with status 253.
#include "rprime/core/status.hpp"

int main() { rprime::core::panic("deliberate panic from trap_panic"); }
