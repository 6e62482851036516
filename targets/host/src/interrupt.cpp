#include "rprime/host/interrupt.hpp"

#include "rprime/posix/signals.hpp"

namespace rprime::host {

void install_interrupt_handlers() { posix::install_stop_handlers(); }

int interrupted_exit_code() { return posix::signal_exit_code(experiment::interrupt_signal()); }

}  // namespace rprime::host
