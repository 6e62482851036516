#include "rprime/experiment/interrupt_flag.hpp"

#include "rprime/posix/signals.hpp"

namespace rprime::experiment {

// The flag is posix::stop_signal()'s: the one the program's handlers set.
bool interrupted() { return posix::stop_signal() != 0; }
int interrupt_signal() { return posix::stop_signal(); }
int record_interrupt(int sig) { return posix::record_stop(sig); }
void clear_interrupt() { posix::clear_stop(); }
void request_interrupt() { posix::request_interrupt(); }

}  // namespace rprime::experiment
