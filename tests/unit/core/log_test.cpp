// Logging: one line a message on stderr, "[tag] level: message", filtered by level.

#include "teleop/core/log.hpp"

#include <gtest/gtest.h>

#include <string>

namespace teleop::log {
namespace {

TEST(Log, ConcatenatesArgumentsOfAnyStreamableType) {
  EXPECT_EQ(concat("seq ", 42, ", ", 1.5, " s"), "seq 42, 1.5 s");
}

TEST(Log, WritesOneTaggedLinePerMessage) {
  configure("teleop-test", Level::kDebug);
  ::testing::internal::CaptureStderr();
  info("published ", 3, " samples");
  error("bus off");
  EXPECT_EQ(::testing::internal::GetCapturedStderr(),
            "[teleop-test] info: published 3 samples\n[teleop-test] error: bus off\n");
}

TEST(Log, DropsMessagesBelowTheConfiguredLevel) {
  configure("teleop-test", Level::kWarn);
  ::testing::internal::CaptureStderr();
  debug("hidden");
  info("hidden");
  warn("shown");
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "[teleop-test] warning: shown\n");
}

}  // namespace
}  // namespace teleop::log
