#include "rprime/host/interrupt.hpp"

#include <atomic>
#include <csignal>

namespace rprime::host {
namespace {

// The number of the first signal that arrived (0: none), set by the signal
// handler (or request_interrupt() on any thread), read by every thread that
// polls interrupted() (the experiment's workers). A lock-free atomic is both
// async-signal-safe and free of data races; a volatile sig_atomic_t is only
// the former.
std::atomic<int> g_signal{0};
static_assert(std::atomic<int>::is_always_lock_free);

extern "C" void on_signal(int sig) {
  if (g_signal.load() != 0) {
    (void)std::signal(sig, SIG_DFL);
    (void)std::raise(sig);
    return;
  }
  g_signal.store(sig);
}

}  // namespace

void install_interrupt_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;  // no SA_RESTART: blocking reads return EINTR
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGHUP, &sa, nullptr);
}

bool interrupted() { return g_signal.load() != 0; }
int interrupt_signal() { return g_signal.load(); }
int interrupted_exit_code() {
  const int sig = g_signal.load();
  return 128 + (sig != 0 ? sig : SIGINT);
}
void clear_interrupt() { g_signal.store(0); }
void request_interrupt() { g_signal.store(SIGINT); }

}  // namespace rprime::host
