#include "teleop/core/shutdown.hpp"

#include <algorithm>
#include <atomic>
#include <csignal>

#include "teleop/core/time.hpp"

namespace teleop {
namespace {
std::atomic<bool> g_shutdown{false};
static_assert(std::atomic<bool>::is_always_lock_free);

extern "C" void on_signal(int /*signum*/) { g_shutdown.store(true); }
}  // namespace

void install_shutdown_handlers() {
  struct sigaction action {};
  action.sa_handler = on_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = 0;  // no SA_RESTART: blocking calls return EINTR and loops re-check the flag
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

bool shutdown_requested() { return g_shutdown.load(); }
void request_shutdown() { g_shutdown.store(true); }

bool wait_for_shutdown(std::int64_t timeout_ns) {
  constexpr std::int64_t kPollNs = 10 * kNsPerMs;
  const std::int64_t end = monotonic_ns() + timeout_ns;
  while (!shutdown_requested()) {
    const std::int64_t now = monotonic_ns();
    if (now >= end) return false;
    sleep_until_monotonic(std::min(end, now + kPollNs));
  }
  return true;
}

}  // namespace teleop
