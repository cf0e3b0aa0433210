#include "signals.hpp"

#include <atomic>
#include <csignal>
#include <cstring>

#include <unistd.h>

namespace gaitevo {
namespace {

std::atomic<int> g_signal{0};
std::atomic<int> g_count{0};
static_assert(std::atomic<int>::is_always_lock_free, "signal flags must be lock-free");

void write_stderr(const char* s) {
  ssize_t ignored = ::write(STDERR_FILENO, s, std::strlen(s));
  (void)ignored;
}

extern "C" void on_stop_signal(int signo) {
  if (g_count.fetch_add(1) >= 1) {
    write_stderr("gaitevo: second signal: exiting at once (the last checkpoint stays valid)\n");
    ::_exit(128 + signo);
  }
  g_signal.store(signo);
  write_stderr("gaitevo: stop requested: finishing with the last complete generation (a second signal exits at once)\n");
}

}  // namespace

void install_stop_handlers(bool terminal_signals) {
  struct sigaction sa;
  std::memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  sigaction(SIGUSR1, &sa, nullptr);
  sigaction(SIGUSR2, &sa, nullptr);
  if (terminal_signals) {
    sigaction(SIGTERM, &sa, nullptr);
    sigaction(SIGINT, &sa, nullptr);
  }
}

bool stop_requested() { return g_count.load(std::memory_order_relaxed) > 0; }
int stop_signal() { return g_signal.load(); }

void clear_stop_request() {
  g_count.store(0);
  g_signal.store(0);
}

void request_stop(int signo) {
  g_signal.store(signo);
  g_count.fetch_add(1);
}

}  // namespace gaitevo
