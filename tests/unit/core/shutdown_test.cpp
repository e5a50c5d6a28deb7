// Shutdown on SIGINT/SIGTERM: the handler sets a flag that loops poll.
// The flag is process-wide and cannot be cleared, so one test walks the whole sequence.

#include "teleop/core/shutdown.hpp"

#include <gtest/gtest.h>

#include <csignal>

#include "teleop/core/time.hpp"

namespace teleop {
namespace {

TEST(Shutdown, TurnsSigtermIntoAShutdownRequestThatEndsAWait) {
  if (shutdown_requested()) GTEST_SKIP() << "shutdown was already requested in this process";
  install_shutdown_handlers();

  const std::int64_t start = monotonic_ns();
  EXPECT_FALSE(wait_for_shutdown(30 * kNsPerMs));
  EXPECT_GE(monotonic_ns() - start, 30 * kNsPerMs);
  EXPECT_FALSE(shutdown_requested());

  ASSERT_EQ(std::raise(SIGTERM), 0);  // with the handler installed, the process survives
  EXPECT_TRUE(shutdown_requested());
  const std::int64_t before_wait = monotonic_ns();
  EXPECT_TRUE(wait_for_shutdown(60 * kNsPerS));
  EXPECT_LT(monotonic_ns() - before_wait, 5 * kNsPerS);  // generous: it returns at once
}

}  // namespace
}  // namespace teleop
