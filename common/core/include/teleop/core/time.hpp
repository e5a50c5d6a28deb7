#pragma once
// Clocks. Stamps that travel between machines are CLOCK_REALTIME (ns since the epoch);
// periods, timeouts and deadlines inside a process use CLOCK_MONOTONIC.

#include <cstdint>

namespace teleop {

constexpr std::int64_t kNsPerMs = 1'000'000;
constexpr std::int64_t kNsPerS = 1'000'000'000;

/// CLOCK_REALTIME in ns since the epoch; what Header.stamp_ns carries.
std::int64_t realtime_ns();
/// CLOCK_MONOTONIC in ns; for periods and timeouts only, never sent.
std::int64_t monotonic_ns();
/// Sleeps until the CLOCK_MONOTONIC time `deadline_ns` (absolute, immune to clock steps).
void sleep_until_monotonic(std::int64_t deadline_ns);

/// A fixed-rate loop timer on CLOCK_MONOTONIC that does not drift: tick k is due at
/// start + k * period. After an overrun it skips the missed ticks instead of bursting.
class RateTimer {
 public:
  /// Requires rate_hz > 0 and finite (callers validate user input first).
  explicit RateTimer(double rate_hz);
  /// Sleeps until the next tick is due; returns the number of ticks skipped (0 when on time).
  std::int64_t wait();
  std::int64_t period_ns() const { return period_ns_; }

 private:
  std::int64_t period_ns_;
  std::int64_t next_ns_;
};

}  // namespace teleop
