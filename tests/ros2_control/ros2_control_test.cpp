// The ros2_control backends (teleop::ros2_control) against teleop-ros2-control-sim, a
// SIMULATED ros2_control node in another process, over real Fast DDS participants in ROS 2's
// wire form (rt/joint_states, sensor_msgs::msg::dds_::JointState_). Every wait is on a
// condition with a deadline.
#include <signal.h>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <teleop/idl/ros2_std/standard_msgsPubSubTypes.h>

#include "other_publisher.hpp"
#include "sim.hpp"
#include "support/process.hpp"
#include "teleop/core/error.hpp"
#include "teleop/hand/profile.hpp"
#include "teleop/ros2_control/backend.hpp"

namespace teleop::ros2_control {
namespace {

using namespace std::chrono_literals;
using hardware::Health;
using hardware::WriteStatus;
using testing::eventually;

std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

const std::vector<std::string> kFr3 = {"fr3_joint1", "fr3_joint2", "fr3_joint3", "fr3_joint4",
                                       "fr3_joint5", "fr3_joint6", "fr3_joint7"};
const std::vector<double> kFr3Ready = {0.0, -0.785398, 0.0, -2.356194, 0.0, 1.570796, 0.785398};

Ros2ControlConfig config_for(const testing::TestDomain& domain, const std::string& controller) {
  Ros2ControlConfig c;
  c.domain = domain.id();
  c.controller = controller;
  c.controller_name = controller + "_controller";
  c.command_rate_hz = 200.0;
  c.start_timeout_s = 20.0;  // a loaded machine; the waits end as soon as the condition holds
  c.stale_ms = 300.0;        // the sim publishes every 5 ms; a loaded machine stalls it at times
  return c;
}

/// Reads (and so publishes) for `n` calls of `period` each.
void run_arm(Ros2ControlArm& arm, int n, std::chrono::microseconds period = 5ms) {
  for (int i = 0; i < n; ++i) (void)arm.read(now_ns(), period);
}

bool near(const std::vector<double>& a, const std::vector<double>& b, double tol) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::abs(a[i] - b[i]) > tol) return false;
  }
  return true;
}

std::vector<double> to_vector(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }

TEST(Ros2ControlArm, StartsFromTheMeasuredPoseAndFollowsAForwardPositionController) {
  testing::TestDomain domain;
  Sim sim(domain, kFr3, kFr3Ready, {"--reverse-names"});  // matched by name, not by order
  Ros2ControlArm arm(config_for(domain, "forward_position"), kFr3);
  arm.activate(now_ns());
  ASSERT_EQ(arm.health(now_ns()).health, Health::kOk) << arm.health(now_ns()).reason;
  const auto m = arm.read(now_ns(), 0us);
  ASSERT_TRUE(m.has_value());
  EXPECT_TRUE(near(to_vector(m->q), kFr3Ready, 1e-5));

  // The first command the controller takes is the measured pose.
  ASSERT_TRUE(eventually(
      [&] {
        run_arm(arm, 2);
        return !sim.commands().empty();
      },
      10s))
      << "no command reached the SIMULATED controller";
  const SimCommand first = sim.commands().front();
  EXPECT_EQ(first.kind, "forward");
  EXPECT_TRUE(near(first.command, first.measured, 1e-5));
  EXPECT_TRUE(near(first.command, kFr3Ready, 1e-5));

  // A setpoint moves the SIMULATED joints there (the controller's joint order is the arm's).
  std::vector<double> target = kFr3Ready;
  target[0] = 0.3;
  target[6] = 0.5;
  const Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXd>(target.data(), 7);
  const Eigen::VectorXd qd = Eigen::VectorXd::Zero(7);
  ASSERT_TRUE(eventually(
      [&] {
        EXPECT_EQ(arm.write(q, qd, now_ns()), WriteStatus::kAccepted);
        const auto r = arm.read(now_ns(), 5ms);
        return r && near(to_vector(r->q), target, 1e-3);
      },
      10s))
      << "the SIMULATED arm did not reach the setpoint";
  const Ros2ControlCounters c = arm.counters();
  EXPECT_GT(c.commands_published, 1u);
  EXPECT_EQ(c.dropped_non_finite + c.dropped_name_mismatch + c.dropped_size_mismatch, 0u);
  EXPECT_EQ(c.subscribers, 1);
  arm.deactivate();
  EXPECT_EQ(sim.process().stop(5s), 0) << sim.process().stderr_text();
  EXPECT_NE(sim.process().stdout_text().find("SIMULATED"), std::string::npos);
}

TEST(Ros2ControlArm, FollowsAJointTrajectoryControllerWithItsPlannedVelocities) {
  testing::TestDomain domain;
  Sim sim(domain, kFr3, kFr3Ready, {"--controller", "joint_trajectory"});
  Ros2ControlConfig cfg = config_for(domain, "joint_trajectory");
  cfg.send_velocities = true;
  Ros2ControlArm arm(cfg, kFr3);
  arm.activate(now_ns());
  EXPECT_NE(arm.describe().find("/joint_trajectory_controller/joint_trajectory"), std::string::npos)
      << arm.describe();
  std::vector<double> target = kFr3Ready;
  target[2] = -0.4;
  target[4] = 0.3;
  const Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXd>(target.data(), 7);
  const Eigen::VectorXd qd = Eigen::VectorXd::Constant(7, 0.1);
  ASSERT_TRUE(eventually(
      [&] {
        EXPECT_EQ(arm.write(q, qd, now_ns()), WriteStatus::kAccepted);
        const auto r = arm.read(now_ns(), 5ms);
        return r && near(to_vector(r->q), target, 1e-3);
      },
      10s))
      << "the SIMULATED arm did not reach the setpoint through the trajectory controller";
  const std::vector<SimCommand> commands = sim.commands();
  ASSERT_FALSE(commands.empty());
  EXPECT_TRUE(near(commands.front().command, commands.front().measured, 1e-5));
  for (const SimCommand& c : commands) EXPECT_EQ(c.kind, "trajectory");
  EXPECT_TRUE(near(commands.back().command, target, 1e-9));
  arm.deactivate();
}

TEST(Ros2ControlArm, CommandsNothingBeforeTheFirstJointStates) {
  testing::TestDomain domain;
  Sim sim(domain, kFr3, kFr3Ready, {"--start-stopped"});
  Ros2ControlArm arm(config_for(domain, "forward_position"), kFr3);
  std::exception_ptr failure;
  std::thread starter([&] {
    try {
      arm.activate(now_ns());
    } catch (...) {
      failure = std::current_exception();
    }
  });
  // The controller's subscription is there, the state is not: nothing may go out.
  ASSERT_TRUE(eventually([&] { return arm.counters().subscribers == 1; }, 10s));
  const Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXd>(kFr3Ready.data(), 7);
  EXPECT_EQ(arm.write(q, Eigen::VectorXd::Zero(7), now_ns()), WriteStatus::kNotReady);
  EXPECT_EQ(arm.health(now_ns()).health, Health::kStarting);
  EXPECT_EQ(arm.counters().commands_published, 0u);
  EXPECT_EQ(arm.counters().states_received, 0u);
  sim.signal(SIGUSR2);  // the broadcaster starts
  starter.join();
  ASSERT_FALSE(failure) << "activate() threw";
  ASSERT_TRUE(eventually(
      [&] {
        run_arm(arm, 2);
        return !sim.commands().empty();
      },
      10s));
  const SimCommand first = sim.commands().front();
  EXPECT_TRUE(near(first.command, first.measured, 1e-5));
}

TEST(Ros2ControlArm, FaultsAndHoldsOnStaleJointStatesAndResumesFromTheMeasuredPose) {
  testing::TestDomain domain;
  Sim sim(domain, kFr3, kFr3Ready, {});
  Ros2ControlConfig cfg = config_for(domain, "forward_position");
  Ros2ControlArm arm(cfg, kFr3);
  arm.activate(now_ns());
  run_arm(arm, 5);
  sim.signal(SIGUSR1);  // the broadcaster stops
  ASSERT_TRUE(eventually(
      [&] {
        run_arm(arm, 1);
        return arm.health(now_ns()).health == Health::kFault;
      },
      10s));
  const std::string reason = arm.health(now_ns()).reason;
  EXPECT_NE(reason.find("/joint_states stale: "), std::string::npos) << reason;
  EXPECT_NE(reason.find("no valid state for more than 300 ms"), std::string::npos) << reason;
  std::vector<double> target = kFr3Ready;
  target[1] += 0.2;
  const Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXd>(target.data(), 7);
  EXPECT_EQ(arm.write(q, Eigen::VectorXd::Zero(7), now_ns()), WriteStatus::kFault);
  // Hold: nothing published while the fault lasts (the controller keeps its last command).
  const std::uint64_t published = arm.counters().commands_published;
  run_arm(arm, 40);
  EXPECT_EQ(arm.counters().commands_published, published);
  ASSERT_TRUE(eventually([&] { return sim.commands().size() == published; }, 10s))
      << sim.commands().size() << " commands at the controller, " << published << " published";

  sim.signal(SIGUSR2);  // the broadcaster resumes
  ASSERT_TRUE(eventually(
      [&] {
        run_arm(arm, 1);
        return arm.health(now_ns()).health == Health::kOk;
      },
      10s));
  ASSERT_TRUE(eventually(
      [&] {
        run_arm(arm, 1);
        return sim.commands().size() > published;
      },
      10s));
  const SimCommand resumed = sim.commands().at(published);
  EXPECT_TRUE(near(resumed.command, resumed.measured, 1e-5))
      << "the first command after the fault is the measured pose";
}

TEST(Ros2ControlArm, DropsAndCountsNonFinitePositionsFromABestEffortBroadcaster) {
  testing::TestDomain domain;
  Sim sim(domain, kFr3, kFr3Ready, {"--nan-every", "3", "--best-effort-states"});
  Ros2ControlArm arm(config_for(domain, "forward_position"), kFr3);
  arm.activate(now_ns());
  ASSERT_TRUE(eventually(
      [&] {
        run_arm(arm, 1);
        return arm.counters().dropped_non_finite >= 5;
      },
      10s));
  const Ros2ControlCounters c = arm.counters();
  EXPECT_GE(c.states_used, 5u);
  const auto m = arm.read(now_ns(), 0us);
  ASSERT_TRUE(m.has_value());
  EXPECT_TRUE(m->q.allFinite());
  EXPECT_EQ(arm.health(now_ns()).health, Health::kOk);
}

TEST(Ros2ControlArm, RefusesMissingAndExtraJointNamesAtStartNamingThem) {
  testing::TestDomain domain;
  Sim sim(domain, kFr3, kFr3Ready, {"--drop-joint", "fr3_joint7", "--extra-joint", "panda_joint1"});
  Ros2ControlArm arm(config_for(domain, "forward_position"), kFr3);
  try {
    arm.activate(now_ns());
    FAIL() << "activate() took /joint_states without fr3_joint7";
  } catch (const ResourceError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("missing fr3_joint7"), std::string::npos) << what;
    EXPECT_NE(what.find("extra panda_joint1"), std::string::npos) << what;
  }
  EXPECT_EQ(arm.health(now_ns()).health, Health::kStarting);
  EXPECT_TRUE(sim.commands().empty());
}

TEST(Ros2ControlArm, RefusesAControllerThatIsNotThere) {
  testing::TestDomain domain;
  Sim sim(domain, kFr3, kFr3Ready, {"--controller-name", "other_controller"});
  Ros2ControlConfig cfg = config_for(domain, "forward_position");
  cfg.start_timeout_s = 3.0;
  Ros2ControlArm arm(cfg, kFr3);
  try {
    arm.activate(now_ns());
    FAIL() << "activate() without a controller";
  } catch (const ResourceError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("no subscriber on /forward_position_controller/commands"),
              std::string::npos)
        << what;
  }
}

TEST(Ros2ControlArm, ReportsASecondPublisherOnTheCommandTopicAndCommandsNothingBesideIt) {
  testing::TestDomain domain;
  Sim sim(domain, kFr3, kFr3Ready, {});
  Ros2ControlArm arm(config_for(domain, "forward_position"), kFr3);
  arm.activate(now_ns());
  run_arm(arm, 2);
  OtherPublisher other(domain.id(), "rt/forward_position_controller/commands");
  ASSERT_TRUE(other.ok());
  ASSERT_TRUE(eventually(
      [&] {
        run_arm(arm, 1);
        return arm.counters().other_publishers == 1;
      },
      10s));
  const auto h = arm.health(now_ns());
  EXPECT_EQ(h.health, Health::kFault);
  EXPECT_NE(h.reason.find("1 other publisher(s) on /forward_position_controller/commands"),
            std::string::npos)
      << h.reason;
  const Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXd>(kFr3Ready.data(), 7);
  EXPECT_EQ(arm.write(q, Eigen::VectorXd::Zero(7), now_ns()), WriteStatus::kOtherHost);
  const std::uint64_t published = arm.counters().commands_published;
  run_arm(arm, 20);
  EXPECT_EQ(arm.counters().commands_published, published);
  other.remove();
  ASSERT_TRUE(eventually(
      [&] {
        run_arm(arm, 1);
        return arm.health(now_ns()).health == Health::kOk;
      },
      15s))
      << arm.health(now_ns()).reason;
  EXPECT_EQ(arm.counters().other_publishers_seen, 1u);
}

class Sink : public hardware::HandMeasurementSink {
 public:
  void on_measurement(const hardware::HandMeasurement& m, std::int64_t) override {
    last = m;
    ++count;
  }
  std::optional<hardware::HandMeasurement> last;
  int count = 0;
};

std::vector<std::string> names_of(const hand::HandProfile& p) {
  std::vector<std::string> out;
  for (const auto& j : p.joints) out.push_back(j.name);
  return out;
}

TEST(Ros2ControlHand, FollowsAJointTrajectoryControllerWithSinglePointTrajectories) {
  testing::TestDomain domain;
  const hand::HandProfile profile = hand::sah_profile();
  const std::vector<std::string> names = names_of(profile);
  std::vector<double> safe;
  for (const auto& j : profile.joints) safe.push_back(j.safe);
  Sim sim(domain, names, safe, {"--controller", "joint_trajectory", "--reverse-names"});
  Ros2ControlConfig cfg = config_for(domain, "joint_trajectory");
  cfg.time_from_start_s = 0.05;
  Ros2ControlHand hand(cfg, profile);
  hand.activate(now_ns());
  Sink sink;
  ASSERT_TRUE(eventually(
      [&] {
        hand.cycle(now_ns(), 5ms, sink);
        return !sim.commands().empty();
      },
      10s));
  EXPECT_EQ(sim.commands().front().kind, "trajectory");
  EXPECT_TRUE(near(sim.commands().front().command, sim.commands().front().measured, 1e-5));

  // A setpoint within the profile's limits: the SIMULATED joints reach it.
  std::vector<double> target = safe;
  for (std::size_t i = 0; i < target.size(); ++i) {
    const auto& r = profile.joints[i].range;
    target[i] = r.min + 0.6 * (r.max - r.min);
  }
  ASSERT_TRUE(eventually(
      [&] {
        EXPECT_EQ(hand.write(target, {42, 4200}, now_ns()), WriteStatus::kAccepted);
        hand.cycle(now_ns(), 5ms, sink);
        return sink.last && near(std::vector<double>(sink.last->joints.begin(), sink.last->joints.end()),
                                 target, 1e-3);
      },
      10s))
      << "the SIMULATED hand did not reach the setpoint";
  ASSERT_TRUE(sink.last->applied.has_value());
  EXPECT_EQ(sink.last->applied->command_seq, 42u);
  for (const SimCommand& c : sim.commands()) EXPECT_EQ(c.kind, "trajectory");
}

TEST(Ros2ControlHand, RefusesJointNamesOfAnotherCount) {
  Ros2ControlConfig cfg;
  cfg.joints = {"a", "b"};
  try {
    Ros2ControlHand hand(cfg, hand::sah_profile());
    FAIL() << "2 names for 13 joints";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("13 names"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace teleop::ros2_control
