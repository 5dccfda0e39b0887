// The interrupt state of every command and job (interrupt.hpp): SIGINT, SIGTERM and SIGHUP.
#include <unistd.h>

#include <atomic>
#include <csignal>

#include "interrupt.hpp"
#include "nav/core/output_file.hpp"
#include "nav/core/stop_request.hpp"

namespace nav::cli {
namespace {

std::atomic<int> g_signal{0};

extern "C" void onSignal(int signo) {
  int none = 0;
  if (g_signal.compare_exchange_strong(none, signo)) {  // first: stop at the next sample
    nav::requestStop();                                 // and any long query of a library
    return;
  }
  // Second: the user insists. Only async-signal-safe calls from here.
  nav::removeTemporaryFiles();
  ::_exit(128 + signo);
}

}  // namespace

void installInterruptHandler() {
  struct sigaction sa {};
  sa.sa_handler = onSignal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;  // no SA_RESTART: a blocking read returns, and the loop sees interrupted()
  for (int signo : {SIGINT, SIGTERM, SIGHUP}) ::sigaction(signo, &sa, nullptr);
}

bool interrupted() { return g_signal.load(std::memory_order_relaxed) != 0; }

int interruptedExitStatus() {
  const int signo = g_signal.load();
  return 128 + (signo ? signo : SIGINT);
}

}  // namespace nav::cli
