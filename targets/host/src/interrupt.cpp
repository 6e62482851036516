#include "rprime/host/interrupt.hpp"

#include <csignal>

namespace rprime::host {
namespace {

// The first signal is recorded (rprime/experiment/interrupt_flag.hpp); a
// second one restores the default action and raises itself.
extern "C" void on_signal(int sig) {
  if (record_interrupt(sig) != 0) {
    (void)std::signal(sig, SIG_DFL);
    (void)std::raise(sig);
  }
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

int interrupted_exit_code() {
  const int sig = interrupt_signal();
  return 128 + (sig != 0 ? sig : SIGINT);
}

}  // namespace rprime::host
