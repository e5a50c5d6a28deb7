// The SIMULATED hand's joint model: the first-order lag and the speed limit of the profile
// (the ADAPT's servos: 50 ms, 2 /s; the SAH's joints: no lag, 6 rad/s).

#include "teleop/hand/simulated_joints.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace teleop::hand {
namespace {

TEST(SimulatedJoints, StartsAtEachLowerLimitHoldingThere) {
  SimulatedJoints joints(sah_profile());
  joints.advance(1.0);
  const auto ranges = sah_joint_ranges();
  ASSERT_EQ(joints.position().size(), kSahJointCount);
  for (std::size_t j = 0; j < kSahJointCount; ++j) EXPECT_EQ(joints.position()[j], ranges[j].min);
}

TEST(SimulatedJoints, WithoutALagMovesAtTheSpeedLimitAndStopsOnTheSetpoint) {
  SimulatedJoints joints(sah_profile());  // 6 rad/s, no lag
  EXPECT_EQ(joints.time_constant_s(), 0.0);
  joints.set_setpoint(std::vector<double>(kSahJointCount, 0.9));
  joints.advance(0.1);  // 0.6 rad
  EXPECT_NEAR(joints.position()[kIndexProximal], 0.6, 1e-12);
  joints.advance(0.1);
  EXPECT_DOUBLE_EQ(joints.position()[kIndexProximal], 0.9);
  // An abduction's setpoint is clamped to its range (15 deg).
  EXPECT_NEAR(joints.position()[kIndexAbduction], sah_joint_ranges()[kIndexAbduction].max, 1e-12);
}

TEST(SimulatedJoints, FollowsASmallStepThroughTheFirstOrderLag) {
  SimulatedJoints joints(adapt_profile());  // tau 50 ms, 2 /s
  EXPECT_DOUBLE_EQ(joints.time_constant_s(), 0.05);
  std::vector<double> sp(12, 0.0);
  sp[3] = 0.05;  // small: the speed limit (2 /s) never binds, the lag does
  joints.set_setpoint(sp);
  for (int i = 0; i < 50; ++i) joints.advance(0.001);  // one time constant, in 1 ms steps
  EXPECT_NEAR(joints.position()[3], 0.05 * (1.0 - std::exp(-1.0)), 1e-9);
  for (int i = 0; i < 450; ++i) joints.advance(0.001);  // ten time constants
  EXPECT_NEAR(joints.position()[3], 0.05, 0.05 * 1e-4);
  EXPECT_LE(joints.position()[3], 0.05);  // never beyond
}

TEST(SimulatedJoints, NeverMovesFasterThanTheSpeedLimitOfTheProfile) {
  SimulatedJoints joints(adapt_profile());
  joints.set_setpoint(std::vector<double>(12, 1.0));
  double previous = joints.position()[0];
  for (int i = 0; i < 1000; ++i) {
    joints.advance(0.001);
    const double now = joints.position()[0];
    EXPECT_LE(now - previous, 2.0 * 0.001 + 1e-12) << "step " << i;
    EXPECT_LE(now, 1.0);
    previous = now;
  }
  EXPECT_NEAR(joints.position()[0], 1.0, 1e-3);
  // 0 -> 1 at 2 /s takes at least 0.5 s: after 0.25 s at most half-way.
  SimulatedJoints fresh(adapt_profile());
  fresh.set_setpoint(std::vector<double>(12, 1.0));
  for (int i = 0; i < 250; ++i) fresh.advance(0.001);
  EXPECT_LE(fresh.position()[0], 0.5 + 1e-9);
  EXPECT_GT(fresh.position()[0], 0.3);
}

TEST(SimulatedJoints, OverridesTheProfilesLagAndSpeedWhenTold) {
  SimulatedJoints joints(adapt_profile(), 0.0, 0.5);
  joints.set_setpoint(std::vector<double>(12, 1.0));
  joints.advance(0.1);
  EXPECT_NEAR(joints.position()[5], 0.05, 1e-12);
}

TEST(SimulatedJoints, HoldsWhereItIs) {
  SimulatedJoints joints(adapt_profile());
  joints.set_setpoint(std::vector<double>(12, 1.0));
  joints.advance(0.1);
  const JointVector here = joints.position();
  joints.hold();
  joints.advance(1.0);
  EXPECT_TRUE(joints.position() == here);
}

}  // namespace
}  // namespace teleop::hand
