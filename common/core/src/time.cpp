#include "teleop/core/time.hpp"

#include <cerrno>
#include <cmath>
#include <ctime>

namespace teleop {
namespace {
std::int64_t read_clock(clockid_t id) {
  timespec ts{};
  clock_gettime(id, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * kNsPerS + ts.tv_nsec;
}
}  // namespace

std::int64_t duration_ns(double s) {
  if (std::isnan(s)) return 0;
  // Compared as doubles, before any conversion: 1e18 is exact in a double.
  constexpr auto kMax = static_cast<double>(kMaxDurationNs);
  const double ns = s * 1e9;
  if (ns >= kMax) return kMaxDurationNs;
  if (ns <= -kMax) return -kMaxDurationNs;
  return static_cast<std::int64_t>(std::llround(ns));
}

std::int64_t realtime_ns() { return read_clock(CLOCK_REALTIME); }
std::int64_t monotonic_ns() { return read_clock(CLOCK_MONOTONIC); }

void sleep_until_monotonic(std::int64_t deadline_ns) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(deadline_ns / kNsPerS);
  ts.tv_nsec = static_cast<long>(deadline_ns % kNsPerS);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

RateTimer::RateTimer(double rate_hz)
    : period_ns_(static_cast<std::int64_t>(std::llround(1e9 / rate_hz))),
      next_ns_(monotonic_ns() + period_ns_) {}

std::int64_t RateTimer::wait() {
  sleep_until_monotonic(next_ns_);
  const std::int64_t now = monotonic_ns();
  std::int64_t skipped = 0;
  next_ns_ += period_ns_;
  if (now >= next_ns_) {
    skipped = (now - next_ns_) / period_ns_ + 1;
    next_ns_ += skipped * period_ns_;
  }
  return skipped;
}

}  // namespace teleop
