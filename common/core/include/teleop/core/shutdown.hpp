#pragma once
// Clean shutdown on SIGINT/SIGTERM, at any point of a process's life.
//
// Two phases. Until the process first asks whether to stop (shutdown_requested() or
// wait_for_shutdown(), which every component's loop and every start-up wait does), nothing
// would read the flag, so the handler ends the process at once: it writes one line to stderr
// and calls _exit() with the code given to install_shutdown_handlers(). That phase covers
// loading configuration and models, training, opening the bus and creating DDS entities,
// before anything was commanded, so stopping there leaves nothing to tidy, except a file
// being written: a ShutdownDeferral (write_file_atomic() holds one) puts the exit off until
// the file is whole. From the first poll on, the handler only sets the flag and the loops
// stop cleanly.

#include <cstdint>

namespace teleop {

/// Installs SIGINT and SIGTERM handlers that request shutdown. Call once, early in main.
/// `tag` (copied; e.g. the component's name) starts the line written when a signal ends the
/// process before its first poll, which then exits with `early_exit_code`.
void install_shutdown_handlers(const char* tag = "teleop", int early_exit_code = 0);
/// True once SIGINT or SIGTERM arrived (or request_shutdown() was called). Async-signal-safe.
/// The first call (or wait_for_shutdown()) ends the immediate-exit phase.
bool shutdown_requested();
/// Requests shutdown from inside the process (end of a bounded run, fatal error).
void request_shutdown();
/// Sleeps up to `timeout_ns` of CLOCK_MONOTONIC, returning early (true) on a shutdown request.
bool wait_for_shutdown(std::int64_t timeout_ns);

/// While one exists, a signal in the immediate-exit phase only sets the flag; the last one
/// destroyed then ends the process (as the signal would have). Not copyable or movable.
class ShutdownDeferral {
 public:
  ShutdownDeferral();
  ~ShutdownDeferral();
  ShutdownDeferral(const ShutdownDeferral&) = delete;
  ShutdownDeferral& operator=(const ShutdownDeferral&) = delete;
};

}  // namespace teleop
