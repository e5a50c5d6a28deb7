// The project's exception family and the ConfigError message format.

#include "teleop/core/error.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace teleop {
namespace {

TEST(ConfigError, SaysFileKeyValueAndExpectationOnOneLine) {
  const ConfigError e("glove.yaml", "synthetic.period_s", "'0'", "a number in [0.1, 600]");
  EXPECT_STREQ(e.what(), "glove.yaml: synthetic.period_s: got '0', expected a number in [0.1, 600]");
  EXPECT_EQ(e.file(), "glove.yaml");
  EXPECT_EQ(e.key(), "synthetic.period_s");
}

TEST(ConfigError, SaysFileAndMessageForAFileLevelProblem) {
  const ConfigError e("/etc/teleop/absent.yaml", "cannot open the file");
  EXPECT_STREQ(e.what(), "/etc/teleop/absent.yaml: cannot open the file");
  EXPECT_EQ(e.file(), "/etc/teleop/absent.yaml");
  EXPECT_EQ(e.key(), "");
}

TEST(ConfigError, IsATeleopError) {
  try {
    throw ConfigError("f.yaml", "k", "v", "e");
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "f.yaml: k: got v, expected e");
  }
  EXPECT_THROW(throw ConfigError("f.yaml", "m"), std::runtime_error);
}

TEST(ResourceError, IsATeleopErrorWithItsMessage) {
  try {
    throw ResourceError("UDP CAN bus: cannot bind 127.0.0.1:1");
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "UDP CAN bus: cannot bind 127.0.0.1:1");
  }
}

}  // namespace
}  // namespace teleop
