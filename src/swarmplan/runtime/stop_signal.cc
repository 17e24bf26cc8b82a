#include "swarmplan/runtime/stop_signal.h"

#include <signal.h>
#include <sys/prctl.h>
#include <unistd.h>

#include <atomic>

namespace swarmplan::runtime {
namespace {

std::atomic<bool> g_stop{false};
std::atomic<int> g_signal{0};
static_assert(std::atomic<bool>::is_always_lock_free && std::atomic<int>::is_always_lock_free,
              "the signal handler needs lock-free atomics");

extern "C" void onStopSignal(int sig) {
  g_signal.store(sig);
  g_stop.store(true);
}

}  // namespace

void installStopHandlers() {
  struct sigaction sa {};
  sa.sa_handler = onStopSignal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

bool stopRequested() { return g_stop.load(); }
int stopSignal() { return g_signal.load(); }
void requestStop() { g_stop.store(true); }

bool stopWhenParentDies(int parent) {
  ::prctl(PR_SET_PDEATHSIG, SIGTERM);
  if (::getppid() == parent) return true;
  g_signal.store(SIGTERM);
  g_stop.store(true);
  return false;
}

}  // namespace swarmplan::runtime
