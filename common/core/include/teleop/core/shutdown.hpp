#pragma once
// Clean shutdown on SIGINT/SIGTERM: the handler only sets a flag; loops poll it.

#include <cstdint>

namespace teleop {

/// Installs SIGINT and SIGTERM handlers that request shutdown. Call once, early in main.
void install_shutdown_handlers();
/// True once SIGINT or SIGTERM arrived (or request_shutdown() was called). Async-signal-safe.
bool shutdown_requested();
/// Requests shutdown from inside the process (end of a bounded run, fatal error).
void request_shutdown();
/// Sleeps up to `timeout_ns` of CLOCK_MONOTONIC, returning early (true) on a shutdown request.
bool wait_for_shutdown(std::int64_t timeout_ns);

}  // namespace teleop
