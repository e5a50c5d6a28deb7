// Clocks and RateTimer. Time is bounded only from below (deadlines are absolute) or generously.

#include "teleop/core/time.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <limits>

namespace teleop {
namespace {

TEST(DurationNs, RoundsSecondsToNanoseconds) {
  EXPECT_EQ(duration_ns(1.5), 1'500'000'000);
  EXPECT_EQ(duration_ns(0.3), 300'000'000);  // 0.3 * 1e9 is 299999999.99999994
  EXPECT_EQ(duration_ns(0.0), 0);
  EXPECT_EQ(duration_ns(-2.0), -2 * kNsPerS);
}

TEST(DurationNs, ClampsWhatNoInt64HoldsSoThatNowPlusItIsDefined) {
  // --duration 1e300: a cast to int64 would be undefined behaviour.
  EXPECT_EQ(duration_ns(1e300), kMaxDurationNs);
  EXPECT_EQ(duration_ns(std::numeric_limits<double>::infinity()), kMaxDurationNs);
  EXPECT_EQ(duration_ns(-1e300), -kMaxDurationNs);
  EXPECT_EQ(duration_ns(std::numeric_limits<double>::quiet_NaN()), 0);
  EXPECT_EQ(duration_ns(1e9), kMaxDurationNs);
  EXPECT_EQ(duration_ns(999'999'999.0), 999'999'999 * kNsPerS);
  EXPECT_LT(monotonic_ns(), std::numeric_limits<std::int64_t>::max() - kMaxDurationNs);
  EXPECT_LT(realtime_ns(), std::numeric_limits<std::int64_t>::max() - kMaxDurationNs);
}

TEST(RateTimer, TurnsTheRateIntoAPeriodInNanoseconds) {
  EXPECT_EQ(RateTimer(100.0).period_ns(), 10'000'000);
  EXPECT_EQ(RateTimer(1.0).period_ns(), kNsPerS);
  EXPECT_EQ(RateTimer(3.0).period_ns(), 333'333'333);
  EXPECT_EQ(RateTimer(1000.0).period_ns(), kNsPerMs);
}

TEST(RateTimer, DoesNotTickBeforeTheNextPeriodIsDue) {
  const std::int64_t start = monotonic_ns();
  RateTimer timer(200.0);  // 5 ms
  constexpr int kTicks = 10;
  for (int i = 0; i < kTicks; ++i) (void)timer.wait();
  const std::int64_t elapsed = monotonic_ns() - start;
  EXPECT_GE(elapsed, kTicks * timer.period_ns());
  EXPECT_LT(elapsed, 5 * kNsPerS);  // generous
}

TEST(RateTimer, SkipsMissedTicksAfterAnOverrunInsteadOfBursting) {
  const std::int64_t before = monotonic_ns();
  RateTimer timer(20.0);  // 50 ms; tick k is due at start + k * 50 ms, before <= start <= after
  const std::int64_t after = monotonic_ns();
  sleep_until_monotonic(after + 175 * kNsPerMs);  // overrun past ticks 1, 2 and 3
  EXPECT_GE(timer.wait(), 2);
  // The next tick (4 or later) is in the future: the timer does not return at once to catch up.
  (void)timer.wait();
  EXPECT_GE(monotonic_ns(), before + 4 * timer.period_ns());
}

TEST(RateTimer, ReportsNoSkippedTicksWhenOnTime) {
  RateTimer timer(10.0);  // 100 ms leaves ample slack even on a loaded machine
  EXPECT_EQ(timer.wait(), 0);
}

TEST(Clocks, MonotonicNeverGoesBackwards) {
  std::int64_t last = monotonic_ns();
  for (int i = 0; i < 1000; ++i) {
    const std::int64_t now = monotonic_ns();
    ASSERT_GE(now, last);
    last = now;
  }
}

TEST(Clocks, RealtimeIsNanosecondsSinceTheEpoch) {
  constexpr std::int64_t k2020 = 1'577'836'800LL * kNsPerS;  // 2020-01-01T00:00:00Z
  constexpr std::int64_t k2200 = 7'258'118'400LL * kNsPerS;  // 2200-01-01T00:00:00Z
  const std::int64_t now = realtime_ns();
  EXPECT_GT(now, k2020);
  EXPECT_LT(now, k2200);
}

TEST(SleepUntilMonotonic, WakesNoEarlierThanTheDeadline) {
  const std::int64_t deadline = monotonic_ns() + 20 * kNsPerMs;
  sleep_until_monotonic(deadline);
  EXPECT_GE(monotonic_ns(), deadline);
}

TEST(SleepUntilMonotonic, ReturnsAtOnceForAPastDeadline) {
  const std::int64_t start = monotonic_ns();
  sleep_until_monotonic(start - kNsPerS);
  EXPECT_LT(monotonic_ns() - start, kNsPerS);  // generous
}

}  // namespace
}  // namespace teleop
