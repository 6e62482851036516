#include "rprime/host/interrupt.hpp"

#include "rprime/posix/signals.hpp"

namespace rprime::host {

void install_interrupt_handlers() { posix::install_stop_handlers(); }
bool interrupted() { return posix::stop_signal() != 0; }
int interrupt_signal() { return posix::stop_signal(); }
int interrupted_exit_code() { return posix::signal_exit_code(posix::stop_signal()); }
void clear_interrupt() { posix::clear_stop(); }
void request_interrupt() { posix::request_interrupt(); }

}  // namespace rprime::host
