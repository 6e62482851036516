// rprime::core::panic as test programs define it (rprime::panic_host: stderr,
// then abort()) must fail the run on every target.
#include "rprime/core/status.hpp"

int main() { rprime::core::panic("deliberate panic from trap_abort"); }
