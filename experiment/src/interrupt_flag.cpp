#include "rprime/experiment/interrupt_flag.hpp"

#include <atomic>
#include <csignal>

namespace rprime::host {
namespace {

// The number of the first signal that arrived (0: none).
std::atomic<int> g_signal{0};
static_assert(std::atomic<int>::is_always_lock_free);

}  // namespace

bool interrupted() { return g_signal.load() != 0; }
int interrupt_signal() { return g_signal.load(); }
int record_interrupt(int sig) {
  int expected = 0;
  (void)g_signal.compare_exchange_strong(expected, sig);
  return expected;
}
void clear_interrupt() { g_signal.store(0); }
void request_interrupt() { g_signal.store(SIGINT); }

}  // namespace rprime::host
