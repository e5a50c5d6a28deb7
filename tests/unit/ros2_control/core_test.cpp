// The ros2_control backends' decisions (teleop/ros2_control/core.hpp), with an injected clock:
// joint matching by name, and when a command may go out.
#include "teleop/ros2_control/core.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace teleop::ros2_control {
namespace {

using hardware::Health;
using hardware::WriteStatus;
constexpr std::int64_t kMs = 1'000'000;
const double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(JointMatcher, MatchesJointsByNameInAnyOrder) {
  const JointMatcher m({"a", "b", "c"});
  std::vector<double> q, qd;
  ASSERT_EQ(m.extract({"c", "a", "b"}, {3.0, 1.0, 2.0}, {30.0, 10.0, 20.0}, q, qd), MatchResult::kOk);
  EXPECT_EQ(q, (std::vector<double>{1.0, 2.0, 3.0}));
  EXPECT_EQ(qd, (std::vector<double>{10.0, 20.0, 30.0}));
}

TEST(JointMatcher, GivesZeroVelocityWhenTheMessageHasNone) {
  const JointMatcher m({"a", "b"});
  std::vector<double> q, qd;
  ASSERT_EQ(m.extract({"b", "a"}, {2.0, 1.0}, {}, q, qd), MatchResult::kOk);
  EXPECT_EQ(qd, (std::vector<double>{0.0, 0.0}));
}

TEST(JointMatcher, NamesTheMissingTheExtraAndTheDuplicateJoints) {
  const JointMatcher m({"j1", "j2", "j3"}, {"finger"});
  const NameMismatch mm = m.check({"j1", "j1", "j3", "finger", "panda_joint1"});
  EXPECT_EQ(mm.missing, (std::vector<std::string>{"j2"}));
  EXPECT_EQ(mm.extra, (std::vector<std::string>{"panda_joint1"}));
  EXPECT_EQ(mm.duplicate, (std::vector<std::string>{"j1"}));
  EXPECT_EQ(mm.describe(), "missing j2; extra panda_joint1; duplicate j1");
  std::vector<double> q, qd;
  EXPECT_EQ(m.extract({"j1", "j3"}, {0.0, 0.0}, {}, q, qd), MatchResult::kNameMismatch);
}

TEST(JointMatcher, TakesIgnoredNamesBesideTheJoints) {
  const JointMatcher m({"j1"}, {"finger"});
  std::vector<double> q, qd;
  EXPECT_TRUE(m.check({"finger", "j1"}).empty());
  ASSERT_EQ(m.extract({"finger", "j1"}, {kNaN, 0.5}, {}, q, qd), MatchResult::kOk);
  EXPECT_EQ(q, (std::vector<double>{0.5}));  // the ignored joint's NaN does not matter
}

TEST(JointMatcher, RefusesNonFinitePositionsAndVelocitiesAndShortArrays) {
  const JointMatcher m({"a", "b"});
  std::vector<double> q, qd;
  EXPECT_EQ(m.extract({"a", "b"}, {0.0, kNaN}, {}, q, qd), MatchResult::kNonFinite);
  EXPECT_EQ(m.extract({"a", "b"}, {0.0, INFINITY}, {}, q, qd), MatchResult::kNonFinite);
  EXPECT_EQ(m.extract({"a", "b"}, {0.0, 0.0}, {0.0, -INFINITY}, q, qd), MatchResult::kNonFinite);
  EXPECT_EQ(m.extract({"a", "b"}, {0.0}, {}, q, qd), MatchResult::kSizeMismatch);
  EXPECT_EQ(m.extract({"a", "b"}, {0.0, 0.0}, {0.0}, q, qd), MatchResult::kSizeMismatch);
  // A good message after the bad ones still matches (the index cache is per name list).
  EXPECT_EQ(m.extract({"a", "b"}, {1.0, 2.0}, {}, q, qd), MatchResult::kOk);
}

GateOptions options() {
  GateOptions o;
  o.joints = 2;
  o.stale_ns = 100 * kMs;
  o.period_ns = 2 * kMs;
  o.joint_states_topic = "/joint_states";
  o.command_topic = "/fpc/commands";
  return o;
}

TEST(CommandGate, WritesNothingBeforeTheFirstState) {
  CommandGate g(options());
  const std::vector<double> q{0.1, 0.2};
  EXPECT_EQ(g.health(0).health, Health::kStarting);
  EXPECT_EQ(g.write(q, {}, {}, 0), WriteStatus::kNotReady);
  EXPECT_FALSE(g.due(0).has_value());
  EXPECT_FALSE(g.due(50 * kMs).has_value());
  EXPECT_EQ(g.published(), 0u);
}

TEST(CommandGate, SendsTheMeasuredPoseFirstThenTheLatestSetpoint) {
  CommandGate g(options());
  const std::vector<double> measured{0.3, -0.4};
  g.on_state(measured, 10 * kMs);
  ASSERT_EQ(g.health(10 * kMs).health, Health::kOk);
  const std::vector<double> a{1.0, 1.0}, b{2.0, 2.0};
  ASSERT_EQ(g.write(a, {}, {7, 70}, 10 * kMs), WriteStatus::kAccepted);
  ASSERT_EQ(g.write(b, {}, {8, 80}, 10 * kMs), WriteStatus::kAccepted);
  const auto first = g.due(10 * kMs);
  ASSERT_TRUE(first.has_value());
  EXPECT_TRUE(first->measured_pose);
  EXPECT_EQ(first->q, measured);
  EXPECT_FALSE(g.due(11 * kMs).has_value()) << "not due again within the period";
  const auto second = g.due(12 * kMs);
  ASSERT_TRUE(second.has_value());
  EXPECT_FALSE(second->measured_pose);
  EXPECT_EQ(second->q, b) << "the latest write wins";
  EXPECT_EQ(second->tag, (hardware::SetpointTag{8, 80}));
}

TEST(CommandGate, HoldsTheMeasuredPoseWhenNothingWasWritten) {
  CommandGate g(options());
  const std::vector<double> measured{0.3, -0.4};
  g.on_state(measured, 0);
  ASSERT_TRUE(g.due(0).has_value());
  const auto next = g.due(2 * kMs);
  ASSERT_TRUE(next.has_value());
  EXPECT_EQ(next->q, measured);
}

TEST(CommandGate, FaultsAndHoldsOnAStaleStateNamingItsLimit) {
  CommandGate g(options());
  g.on_state(std::vector<double>{0.0, 0.0}, 0);
  ASSERT_TRUE(g.due(0).has_value());
  const auto h = g.health(250 * kMs);
  EXPECT_EQ(h.health, Health::kFault);
  EXPECT_EQ(h.reason, "/joint_states stale: no valid state for more than 100 ms");
  EXPECT_EQ(g.write(std::vector<double>{1.0, 1.0}, {}, {}, 250 * kMs), WriteStatus::kFault);
  EXPECT_FALSE(g.due(250 * kMs).has_value());
  EXPECT_EQ(g.health(100 * kMs).health, Health::kOk) << "exactly the limit is not stale";
}

TEST(CommandGate, ResumesFromTheMeasuredPoseAfterAFault) {
  CommandGate g(options());
  g.on_state(std::vector<double>{0.0, 0.0}, 0);
  ASSERT_TRUE(g.due(0).has_value());
  ASSERT_EQ(g.write(std::vector<double>{1.0, 1.0}, {}, {}, 1 * kMs), WriteStatus::kAccepted);
  ASSERT_FALSE(g.due(300 * kMs).has_value());  // stale
  const std::vector<double> moved{0.5, 0.6};
  g.on_state(moved, 301 * kMs);
  const auto out = g.due(301 * kMs);
  ASSERT_TRUE(out.has_value());
  EXPECT_TRUE(out->measured_pose);
  EXPECT_EQ(out->q, moved);
  const auto next = g.due(303 * kMs);
  ASSERT_TRUE(next.has_value());
  EXPECT_EQ(next->q, moved) << "the setpoint from before the fault is not resumed";
}

TEST(CommandGate, RefusesToCommandBesideAnotherPublisher) {
  CommandGate g(options());
  g.on_state(std::vector<double>{0.0, 0.0}, 0);
  g.set_other_publishers(1, "01.0f.aa");
  const auto h = g.health(0);
  EXPECT_EQ(h.health, Health::kFault);
  EXPECT_NE(h.reason.find("1 other publisher(s) on /fpc/commands (01.0f.aa)"), std::string::npos)
      << h.reason;
  EXPECT_EQ(g.write(std::vector<double>{1.0, 1.0}, {}, {}, 0), WriteStatus::kOtherHost);
  EXPECT_FALSE(g.due(0).has_value());
  g.set_other_publishers(0, "");
  EXPECT_EQ(g.health(0).health, Health::kOk);
}

TEST(CommandGate, OnlyWarnsOfAnotherPublisherWhenConfiguredSo) {
  GateOptions o = options();
  o.refuse_other_publishers = false;
  CommandGate g(o);
  g.on_state(std::vector<double>{0.0, 0.0}, 0);
  g.set_other_publishers(1, "x");
  EXPECT_EQ(g.health(0).health, Health::kOk);
}

TEST(CommandGate, FaultsWhenTheControllerGoes) {
  CommandGate g(options());
  g.on_state(std::vector<double>{0.0, 0.0}, 0);
  g.set_subscribers(0);
  const auto h = g.health(0);
  EXPECT_EQ(h.health, Health::kFault);
  EXPECT_NE(h.reason.find("no subscriber on /fpc/commands"), std::string::npos) << h.reason;
}

TEST(CommandGate, RefusesGarbageSetpoints) {
  CommandGate g(options());
  g.on_state(std::vector<double>{0.0, 0.0}, 0);
  EXPECT_EQ(g.write(std::vector<double>{kNaN, 0.0}, {}, {}, 0), WriteStatus::kFault);
  EXPECT_EQ(g.write(std::vector<double>{0.0}, {}, {}, 0), WriteStatus::kFault);
  EXPECT_EQ(g.write(std::vector<double>{0.0, 0.0}, std::vector<double>{INFINITY, 0.0}, {}, 0),
            WriteStatus::kFault);
  EXPECT_EQ(g.refused_writes(), 3u);
  const auto out = g.due(0);
  ASSERT_TRUE(out.has_value());
  EXPECT_EQ(out->q, (std::vector<double>{0.0, 0.0}));
}

TEST(CommandGate, KeepsItsScheduleAtTheRate) {
  CommandGate g(options());
  g.on_state(std::vector<double>{0.0, 0.0}, 0);
  int sent = 0;
  for (std::int64_t t = 0; t < 100 * kMs; t += kMs / 4) {
    g.on_state(std::vector<double>{0.0, 0.0}, t);
    if (g.due(t)) ++sent;
  }
  EXPECT_EQ(sent, 50);  // 100 ms at 2 ms
}

}  // namespace
}  // namespace teleop::ros2_control
