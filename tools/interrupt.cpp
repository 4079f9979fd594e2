#include "tools/interrupt.h"

namespace helisim::tools {
namespace {

std::atomic<bool> g_stop{false};
std::atomic<int> g_signal{0};
static_assert(std::atomic<bool>::is_always_lock_free && std::atomic<int>::is_always_lock_free,
              "the flags are set from a signal handler");

extern "C" void OnStopSignal(int sig) {
  g_signal.store(sig);
  g_stop.store(true);
  // SA_RESETHAND has restored the default action: a second signal ends the process
}

}  // namespace

InterruptScope::InterruptScope() {
  g_stop.store(false);
  g_signal.store(0);
  struct sigaction sa {};
  sa.sa_handler = OnStopSignal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESETHAND | SA_RESTART;
  sigaction(SIGINT, &sa, &previous_int_);
  sigaction(SIGTERM, &sa, &previous_term_);
}

InterruptScope::~InterruptScope() {
  sigaction(SIGINT, &previous_int_, nullptr);
  sigaction(SIGTERM, &previous_term_, nullptr);
}

const std::atomic<bool>* InterruptScope::flag() const { return &g_stop; }

int InterruptScope::signal() const { return g_signal.load(); }

}  // namespace helisim::tools
