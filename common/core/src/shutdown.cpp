#include "teleop/core/shutdown.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstring>

#include "teleop/core/time.hpp"

namespace teleop {
namespace {
std::atomic<bool> g_shutdown{false};
std::atomic<bool> g_signalled{false};  // g_shutdown came from SIGINT/SIGTERM
std::atomic<bool> g_polled{false};     // someone reads g_shutdown: signals only set it
std::atomic<int> g_deferrals{0};       // files being written: the exit waits for them
std::atomic<int> g_early_exit_code{0};
static_assert(std::atomic<bool>::is_always_lock_free);
static_assert(std::atomic<int>::is_always_lock_free);

// The line written on an immediate exit, composed at install time (the handler may only
// call async-signal-safe functions: write(), _exit()).
char g_early_message[160] = "stopped by a signal before its main loop\n";
std::size_t g_early_message_length = std::strlen(g_early_message);

[[noreturn]] void exit_now() {
  (void)!::write(STDERR_FILENO, g_early_message, g_early_message_length);
  ::_exit(g_early_exit_code.load());
}

extern "C" void on_signal(int /*signum*/) {
  g_shutdown.store(true);
  g_signalled.store(true);
  if (!g_polled.load() && g_deferrals.load() == 0) exit_now();
}
}  // namespace

void install_shutdown_handlers(const char* tag, int early_exit_code) {
  g_early_exit_code.store(early_exit_code);
  const char* const text =
      "] warn: stopped by a signal before its main loop (no file is left half-written)\n";
  std::size_t n = 0;
  const auto put = [&](const char* s) {
    for (; *s != '\0' && n + 1 < sizeof g_early_message; ++s) g_early_message[n++] = *s;
  };
  put("[");
  put(tag);
  put(text);
  g_early_message[n] = '\0';
  g_early_message_length = n;

  struct sigaction action {};
  action.sa_handler = on_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = 0;  // no SA_RESTART: blocking calls return EINTR and loops re-check the flag
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

bool shutdown_requested() {
  g_polled.store(true);
  return g_shutdown.load();
}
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

ShutdownDeferral::ShutdownDeferral() { g_deferrals.fetch_add(1); }

ShutdownDeferral::~ShutdownDeferral() {
  if (g_deferrals.fetch_sub(1) == 1 && !g_polled.load() && g_signalled.load()) exit_now();
}

}  // namespace teleop
