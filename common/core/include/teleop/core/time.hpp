#pragma once
// Clocks. Stamps that travel between machines are CLOCK_REALTIME (ns since the epoch);
// periods, timeouts and deadlines inside a process use CLOCK_MONOTONIC.

#include <cstdint>

namespace teleop {

constexpr std::int64_t kNsPerMs = 1'000'000;
constexpr std::int64_t kNsPerS = 1'000'000'000;

/// The longest duration duration_ns() gives: 1e9 s (31.7 years), in ns. A clock reading plus
/// it stays far within an int64 (CLOCK_REALTIME is about 1.8e18 ns now, the int64 ends at
/// 9.2e18), and a session's manifest holds no longer duration_s either.
constexpr std::int64_t kMaxDurationNs = 1'000'000'000 * kNsPerS;

/// `s` seconds as ns, rounded, clamped to [-kMaxDurationNs, kMaxDurationNs] (NaN: 0). The
/// conversion of every duration a user gives (--duration 1e300, a timeout): a double cast to
/// an int64 it does not fit is undefined behaviour, and `now + duration_ns(s)` is always
/// defined. 1e9 s is as good as "until stopped".
std::int64_t duration_ns(double s);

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
