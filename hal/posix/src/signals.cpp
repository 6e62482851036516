#include "rprime/posix/signals.hpp"

#include <signal.h>

#include <atomic>

namespace rprime::posix {
namespace {

// The first stop signal's number (0: none), set by the handler or by
// request_stop() on any thread.
std::atomic<int> g_signal{0};
static_assert(std::atomic<int>::is_always_lock_free);

}  // namespace

int record_stop(int sig) {
  int expected = 0;
  (void)g_signal.compare_exchange_strong(expected, sig);
  return expected;
}

namespace {

extern "C" void on_stop_signal(int sig) {
  if (record_stop(sig) != 0) {
    (void)::signal(sig, SIG_DFL);
    (void)::raise(sig);
  }
}

}  // namespace

void install_stop_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;  // no SA_RESTART
  for (const int sig : {SIGINT, SIGTERM, SIGHUP}) (void)::sigaction(sig, &sa, nullptr);
}

int stop_signal() { return g_signal.load(); }

void request_stop(int sig) { g_signal.store(sig); }

void request_interrupt() { request_stop(SIGINT); }

void clear_stop() { g_signal.store(0); }

int signal_exit_code(int sig) { return 128 + (sig != 0 ? sig : SIGINT); }

const char* signal_name(int sig) {
  return sig == SIGINT ? "SIGINT" : sig == SIGTERM ? "SIGTERM" : sig == SIGHUP ? "SIGHUP" : "a signal";
}

}  // namespace rprime::posix
