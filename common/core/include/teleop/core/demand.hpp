#pragma once
// Checks of a caller's precondition or an internal invariant that stay on in every build
// (Release's -DNDEBUG included), unlike `assert`. A failed check is a bug in the program, not
// bad input: it prints "FILE:LINE: demand failed: CONDITION: MESSAGE" to stderr and aborts.
// Bad user input (configuration, files, samples) is never checked with these: it throws a
// `teleop::Error` or returns a status (docs/architecture.md, "Errors").

namespace teleop::detail {

/// Prints the failed check's file, line, condition and message to stderr and aborts.
/// `condition` may be null (an unreachable branch). Async-signal-safe enough for a crash: one
/// write of a fixed-size buffer, no allocation.
[[noreturn]] void demand_failed(const char* file, int line, const char* condition,
                                const char* message) noexcept;

}  // namespace teleop::detail

/// Aborts with file, line and `message` (a string literal) unless `condition` holds.
#define TELEOP_DEMAND(condition, message)                                          \
  do {                                                                             \
    if (!(condition)) {                                                            \
      ::teleop::detail::demand_failed(__FILE__, __LINE__, #condition, (message));  \
    }                                                                              \
  } while (false)

/// Marks a branch that cannot be taken (e.g. an enum value a caller can never pass): aborts
/// with file, line and `message` (a string literal) if it is.
#define TELEOP_UNREACHABLE(message) \
  ::teleop::detail::demand_failed(__FILE__, __LINE__, nullptr, (message))
