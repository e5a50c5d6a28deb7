// teleop-hand-server with a hand profile whose hardware: section is backend ros2_control
// (config/hands/sah_ros2_control.yaml) against teleop-ros2-control-sim, the SIMULATED
// ros2_control node, both real processes over real Fast DDS: nothing is commanded before the
// first /joint_states and the first command is the measured pose; the server's commands reach
// the node's hand joints through its forward position and its joint trajectory controller; a
// stale /joint_states is FAULT on teleop/hand/state and nothing is commanded until it ends;
// NaN positions are dropped and counted; a second publisher on the command topic is reported.
// And end to end: teleop-glove and teleop-tracker -> teleop-mapper -> the hand server and the
// arm server, each on a SIMULATED node of its own (the hand's broadcaster on /hand/joint_states).
#include <signal.h>

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <mutex>
#include <optional>
#include <regex>
#include <stdexcept>
#include <thread>

#include "other_publisher.hpp"
#include "sim.hpp"
#include "support/process.hpp"
#include "teleop/core/time.hpp"
#include "teleop/dds/participant.hpp"

namespace teleop::ros2_control {
namespace {

using namespace std::chrono_literals;
using testing::eventually;

const std::vector<std::string> kSah = {
    "thumb_base",     "thumb_abduction", "thumb_proximal",   "thumb_medium",    "index_abduction",
    "index_proximal", "index_medium",    "middle_abduction", "middle_proximal", "middle_medium",
    "ring_abduction", "ring_proximal",   "ring_medium"};
// Within the SAH's limits and not its safe pose (all 0): the server must start where the hand is.
const std::vector<double> kStart = {0.3,   0.1, 0.4, 0.2, 0.05, 0.5, 0.3,
                                    -0.05, 0.6, 0.2, 0.0, 0.7,  0.1};
const std::vector<std::string> kFr3 = {"fr3_joint1", "fr3_joint2", "fr3_joint3", "fr3_joint4",
                                       "fr3_joint5", "fr3_joint6", "fr3_joint7"};

bool near(const std::vector<double>& a, const std::vector<double>& b, double tol) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::abs(a[i] - b[i]) > tol) return false;
  }
  return true;
}

std::vector<double> joints_of(const HandState& s) { return {s.joints().begin(), s.joints().end()}; }

/// `text` with each `from` replaced by its `to`; throws when one is not there (the shipped
/// file changed under the test).
std::string replaced(std::string text,
                     const std::vector<std::pair<std::string, std::string>>& edits) {
  for (const auto& [from, to] : edits) {
    const std::size_t at = text.find(from);
    if (at == std::string::npos) throw std::runtime_error("no '" + from + "' to replace");
    text.replace(at, from.size(), to);
  }
  return text;
}

/// The hand node's options: the hand's broadcaster and controller under the shipped
/// profile's names.
std::vector<std::string> hand_node(std::vector<std::string> extra) {
  extra.insert(extra.end(), {"--joint-states-topic", "/hand/joint_states", "--controller-name",
                             "hand_position_controller"});
  return extra;
}

class HandServerRos2Control : public ::testing::Test {
 protected:
  HandServerRos2Control()
      : participant_({domain_.id(), "", "hand-ros2-control-test"}),
        reader_(participant_, dds::kHandState,
                [this](const HandState& s, const dds::SampleMeta&) {
                  const std::lock_guard lock(mutex_);
                  states_.push_back(s);
                }),
        writer_(participant_, dds::kHandCommand) {}

  /// config/hands/sah_ros2_control.yaml on this test's domain, with a loaded machine's stale
  /// and start times, and `edits` on top.
  std::string profile(std::vector<std::pair<std::string, std::string>> edits = {}) const {
    std::ifstream in(testing::source_dir() + "/config/hands/sah_ros2_control.yaml");
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    edits.insert(edits.begin(), {{"domain: 0", "domain: " + domain_.str()},
                                 {"stale_ms: 100", "stale_ms: 300"},
                                 {"start_timeout_s: 5", "start_timeout_s: 20"}});
    const std::string path = testing::temp_path("sah_ros2_control.yaml");
    std::ofstream(path) << replaced(text, edits);
    return path;
  }
  void start_server(const std::string& profile_file) {
    server_.emplace("teleop-hand-server",
                    std::vector<std::string>{"--domain", domain_.str(), "--hand", profile_file});
  }
  std::optional<HandState> last() {
    const std::lock_guard lock(mutex_);
    if (states_.empty()) return std::nullopt;
    return states_.back();
  }
  std::vector<HandState> states() {
    const std::lock_guard lock(mutex_);
    return states_;
  }
  /// Sends `n` joint commands at 100 Hz.
  void send(int n, const std::vector<double>& joints) {
    for (int i = 0; i < n; ++i) {
      HandCommand c;
      c.header().seq(++seq_);
      c.header().stamp_ns(realtime_ns());
      c.header().origin_stamp_ns(realtime_ns());
      c.header().source("hand-ros2-control-test");
      c.mode(MODE_JOINT);
      c.joints(joints);
      ASSERT_TRUE(writer_.write(c));
      std::this_thread::sleep_for(10ms);  // the operator's pace, not a wait for anything
    }
  }
  /// How often `what` is in the server's log.
  std::size_t logged(const std::string& what) const {
    const std::string log = server_->stderr_text() + server_->stdout_text();
    std::size_t n = 0;
    for (std::size_t at = log.find(what); at != std::string::npos; at = log.find(what, at + 1)) ++n;
    return n;
  }

  testing::TestDomain domain_;
  dds::Participant participant_;
  std::mutex mutex_;
  std::vector<HandState> states_;
  dds::Reader<HandStatePubSubType> reader_;
  dds::Writer<HandCommandPubSubType> writer_;
  std::optional<testing::Process> server_;
  std::uint64_t seq_ = 0;
};

TEST_F(HandServerRos2Control, CommandsNothingWithoutJointStatesAndRefusesToStart) {
  Sim sim(domain_, kSah, kStart, hand_node({"--start-stopped"}));
  start_server(profile({{"start_timeout_s: 20", "start_timeout_s: 2"}}));
  const std::optional<int> code = server_->wait(testing::scaled(20s));
  ASSERT_TRUE(code.has_value()) << "the server ran without /joint_states";
  EXPECT_NE(*code, 0);
  EXPECT_EQ(logged("no sensor_msgs/msg/JointState on /hand/joint_states"), 1u)
      << server_->stderr_text();
  EXPECT_TRUE(sim.commands().empty()) << "a command went out before the first /joint_states";
  EXPECT_TRUE(states().empty()) << "a hand state without a measured hand";
}

TEST_F(HandServerRos2Control, StartsAtTheMeasuredPoseFollowsCommandsAndFaultsOnStaleStates) {
  Sim sim(domain_, kSah, kStart, hand_node({"--reverse-names"}));
  start_server(profile());
  ASSERT_TRUE(eventually([&] { return last().has_value() && writer_.matched() >= 1; }, 20s))
      << server_->stderr_text();
  EXPECT_TRUE(near(joints_of(*last()), kStart, 1e-4)) << "the state is the node's measured hand";
  EXPECT_EQ(last()->status(), HAND_NO_COMMAND);
  // The first command the controller took is the measured pose.
  ASSERT_TRUE(eventually([&] { return !sim.commands().empty(); }, 10s));
  EXPECT_EQ(sim.commands().front().kind, "forward");
  EXPECT_TRUE(near(sim.commands().front().command, sim.commands().front().measured, 1e-5));
  EXPECT_TRUE(near(sim.commands().front().command, kStart, 1e-5));

  // A target within the limits: the SIMULATED hand joints get there, the state shows them.
  const std::vector<double> target = {1.0, -0.2, 1.2, 0.8,  0.2, 1.0, 0.9,
                                      0.1, 1.1,  0.7, -0.1, 0.4, 1.3};
  ASSERT_TRUE(eventually(
      [&] {
        send(5, target);
        const auto s = last();
        return s && s->status() == HAND_OK && near(joints_of(*s), target, 2e-3);
      },
      20s))
      << server_->stderr_text();
  EXPECT_GT(last()->applied_command_seq(), 0u);
  EXPECT_TRUE(near(sim.commands().back().command, target, 1e-9)) << "the node was commanded";

  sim.signal(SIGUSR1);  // the broadcaster stops
  ASSERT_TRUE(eventually([&] { return last()->status() == HAND_FAULT; }, 10s))
      << server_->stderr_text();
  const std::size_t commands = sim.commands().size();
  std::vector<double> other = target;
  other[0] = 0.2;
  send(30, other);  // commands during the fault reach nothing
  EXPECT_EQ(last()->status(), HAND_FAULT);
  EXPECT_EQ(sim.commands().size(), commands) << "commanded while /joint_states was stale";
  sim.signal(SIGUSR2);  // and resumes
  ASSERT_TRUE(eventually([&] { return last()->status() != HAND_FAULT; }, 10s))
      << server_->stderr_text();
  ASSERT_TRUE(eventually([&] { return sim.commands().size() > commands; }, 10s));
  const SimCommand resumed = sim.commands().at(commands);
  EXPECT_TRUE(near(resumed.command, resumed.measured, 1e-5)) << "resumed from the measured pose";

  EXPECT_EQ(server_->stop(testing::scaled(5s)), 0) << server_->stderr_text();
  // Logged once when it starts (naming the cause) and once when it ends.
  EXPECT_EQ(logged("error: FAULT: /hand/joint_states stale"), 1u) << server_->stderr_text();
  EXPECT_EQ(logged("again (was FAULT: /hand/joint_states stale"), 1u) << server_->stderr_text();
  EXPECT_EQ(sim.process().stop(5s), 0) << sim.process().stderr_text();
}

TEST_F(HandServerRos2Control, DrivesAJointTrajectoryController) {
  Sim sim(domain_, kSah, kStart, hand_node({"--controller", "joint_trajectory"}));
  start_server(profile({{"controller: forward_position", "controller: joint_trajectory"}}));
  ASSERT_TRUE(eventually([&] { return last().has_value() && writer_.matched() >= 1; }, 20s))
      << server_->stderr_text();
  std::vector<double> target = kStart;
  target[2] = 1.4;
  target[12] = 0.9;
  ASSERT_TRUE(eventually(
      [&] {
        send(5, target);
        const auto s = last();
        return s && s->status() == HAND_OK && near(joints_of(*s), target, 2e-3);
      },
      20s))
      << server_->stderr_text();
  const std::vector<SimCommand> commands = sim.commands();
  ASSERT_FALSE(commands.empty());
  EXPECT_TRUE(near(commands.front().command, kStart, 1e-5)) << "the first point: the measured pose";
  for (const SimCommand& c : commands) EXPECT_EQ(c.kind, "trajectory");
  EXPECT_EQ(server_->stop(testing::scaled(5s)), 0) << server_->stderr_text();
}

TEST_F(HandServerRos2Control, DropsAndCountsNaNPositionsAndReportsASecondPublisher) {
  Sim sim(domain_, kSah, kStart, hand_node({"--nan-every", "3"}));
  start_server(profile());
  ASSERT_TRUE(eventually([&] { return last().has_value() && writer_.matched() >= 1; }, 20s))
      << server_->stderr_text();
  // No state carries a NaN: the sim's every third /joint_states was dropped.
  ASSERT_TRUE(eventually([&] { return states().size() > 50; }, 10s));
  for (const HandState& s : states()) {
    for (double v : s.joints()) ASSERT_TRUE(std::isfinite(v)) << "a NaN reached teleop/hand/state";
  }
  EXPECT_NE(last()->status(), HAND_FAULT) << "two good states in three keep the hand measured";

  OtherPublisher other(domain_.id(), "rt/hand_position_controller/commands");
  ASSERT_TRUE(other.ok());
  ASSERT_TRUE(eventually([&] { return last()->status() == HAND_FAULT; }, 10s))
      << server_->stderr_text();
  const std::size_t commands = sim.commands().size();
  send(20, kStart);
  EXPECT_EQ(sim.commands().size(), commands) << "commanded beside another publisher";
  other.remove();
  ASSERT_TRUE(eventually([&] { return last()->status() != HAND_FAULT; }, 15s))
      << server_->stderr_text();

  EXPECT_EQ(server_->stop(testing::scaled(5s)), 0) << server_->stderr_text();
  EXPECT_EQ(logged("error: FAULT: 1 other publisher(s) on /hand_position_controller/commands"), 1u)
      << server_->stderr_text();
  // The exit line counts the dropped states.
  std::smatch m;
  const std::string log = server_->stderr_text();
  ASSERT_TRUE(
      std::regex_search(log, m, std::regex(R"(\((\d+) with a NaN or infinite value dropped)")))
      << log;
  EXPECT_GT(std::stoul(m[1]), 10u) << m[0];
}

// The pipeline end to end: the SIMULATED glove and wrist -> teleop-mapper -> the hand server
// and the arm server, each commanding a SIMULATED ros2_control node of its own.
TEST_F(HandServerRos2Control, TheGloveAndTheWristDriveTheSimulatedHandAndFr3Joints) {
  Sim hand_sim(domain_, kSah, std::vector<double>(kSah.size(), 0.0), hand_node({}));
  const std::vector<double> ready = {0.0, -0.785398, 0.0, -2.356194, 0.0, 1.570796, 0.785398};
  Sim arm_sim(domain_, kFr3, ready, {"--controller", "joint_trajectory"});
  const std::string arm_hw = testing::temp_path("arm_hardware.yaml");
  {
    std::ofstream out(arm_hw);
    out << "hardware:\n  backend: ros2_control\n  ros2_control:\n"
        << "    controller: joint_trajectory\n    controller_name: joint_trajectory_controller\n"
        << "    command_rate_hz: 200\n    stale_ms: 300\n    start_timeout_s: 20\n"
        << "    domain: " << domain_.id() << "\n    joints: [" << csv_list(kFr3) << "]\n";
  }
  testing::Process arm("teleop-arm-server",
                       {"--domain", domain_.str(), "--config",
                        testing::source_dir() + "/config/arm/fr3.yaml", "--hardware", arm_hw});
  start_server(profile());
  ASSERT_TRUE(eventually([&] { return last().has_value(); }, 20s)) << server_->stderr_text();
  const std::vector<std::string> domain_args{"--domain", domain_.str()};
  testing::Process mapper("teleop-mapper", domain_args);
  std::vector<std::string> source_args = domain_args;
  source_args.insert(source_args.end(), {"--duration", "4", "--wait-readers", "1"});
  testing::Process glove("teleop-glove", source_args);
  testing::Process tracker("teleop-tracker", source_args);
  const std::size_t hand_before = hand_sim.commands().size();
  const std::size_t arm_before = arm_sim.commands().size();
  ASSERT_TRUE(eventually([&] { return !glove.running() && !tracker.running(); }, 30s));
  EXPECT_EQ(glove.wait(1s), 0) << glove.stderr_text();
  EXPECT_EQ(tracker.wait(1s), 0) << tracker.stderr_text();
  EXPECT_EQ(mapper.stop(testing::scaled(5s)), 0) << mapper.stderr_text();

  // The glove's motion reached the SIMULATED hand joints through the forward controller, and
  // teleop/hand/state showed them moving, with commands applied.
  const std::vector<SimCommand> hand_commands = hand_sim.commands();
  ASSERT_GT(hand_commands.size(), hand_before + 100);
  double hand_moved = 0.0;
  for (const SimCommand& c : hand_commands) {
    EXPECT_EQ(c.kind, "forward");
    for (double v : c.command) hand_moved = std::max(hand_moved, std::abs(v));
  }
  EXPECT_GT(hand_moved, 0.1) << "rad: the largest commanded hand joint";
  std::size_t applied = 0;
  double state_moved = 0.0;
  for (const HandState& s : states()) {
    if (s.status() != HAND_OK || s.applied_command_seq() == 0) continue;
    ++applied;
    for (double v : s.joints()) state_moved = std::max(state_moved, std::abs(v));
  }
  EXPECT_GT(applied, 50u) << "states that carry an applied command";
  EXPECT_GT(state_moved, 0.1) << "rad: the largest measured hand joint on teleop/hand/state";
  // And the wrist's motion the SIMULATED FR3's, through the trajectory controller.
  const std::vector<SimCommand> arm_commands = arm_sim.commands();
  ASSERT_GT(arm_commands.size(), arm_before + 100);
  double arm_moved = 0.0;
  for (const SimCommand& c : arm_commands) {
    EXPECT_EQ(c.kind, "trajectory");
    for (std::size_t j = 0; j < c.command.size(); ++j) {
      arm_moved = std::max(arm_moved, std::abs(c.command[j] - ready[j]));
    }
  }
  EXPECT_GT(arm_moved, 0.01) << "rad: the largest commanded FR3 excursion from the start";
  EXPECT_EQ(server_->stop(testing::scaled(5s)), 0) << server_->stderr_text();
  EXPECT_EQ(arm.stop(testing::scaled(5s)), 0) << arm.stderr_text();
}

}  // namespace
}  // namespace teleop::ros2_control
