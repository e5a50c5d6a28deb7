// TELEOP_DEMAND stays on in the build users run: this file is compiled with the tree's flags,
// and the normal tree's are -O2 -DNDEBUG (the last test skips, saying so, where they are not).
#include "teleop/core/demand.hpp"

#include <gtest/gtest.h>

#include <cassert>
#include <string>

namespace {

constexpr int kDemandLine = __LINE__ + 3;  // the line of the TELEOP_DEMAND below

int checked_half(int even) {
  TELEOP_DEMAND(even % 2 == 0, "checked_half takes an even number");
  return even / 2;
}

int pick(int which) {
  switch (which) {
    case 0: return 10;
    case 1: return 11;
    default: TELEOP_UNREACHABLE("pick takes 0 or 1");
  }
}

TEST(Demand, PassesWhenTheConditionHolds) {
  EXPECT_EQ(checked_half(8), 4);
  EXPECT_EQ(pick(1), 11);
}

TEST(DemandDeathTest, AbortsWithFileLineConditionAndMessage) {
  EXPECT_DEATH(checked_half(3), "demand_test\\.cpp:" + std::to_string(kDemandLine) +
                                    ": demand failed: even % 2 == 0: checked_half takes an "
                                    "even number");
}

TEST(DemandDeathTest, UnreachableAbortsWithFileLineAndMessage) {
  EXPECT_DEATH(pick(7), "demand_test\\.cpp:[0-9]+: unreachable: pick takes 0 or 1");
}

// The point of the macro: where `assert` is compiled out (the normal and the release trees),
// the demand still fires.
TEST(DemandDeathTest, FiresWhereAssertIsCompiledOut) {
#ifdef NDEBUG
  assert(false && "compiled out under NDEBUG");  // a no-op here: this line would abort otherwise
  EXPECT_DEATH(checked_half(5), "demand failed");
#else
  GTEST_SKIP() << "this tree is built without NDEBUG; the normal tree (-DNDEBUG) runs this";
#endif
}

}  // namespace
