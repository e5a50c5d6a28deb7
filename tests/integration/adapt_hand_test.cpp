// Paper 2 on the ADAPT hand, the real executables over real Fast DDS and the simulated CAN bus
// (UDP loopback; SocketCAN with TELEOP_TEST_CAN_DEVICE): the gesture operator -> teleop-mapper
// --mapping gesture -> teleop-hand-server --hand adapt -> the SIMULATED ADAPT hand
// (teleop-hand-sim --hand adapt). And a hand server of the SAH profile on the bus of a
// simulated ADAPT hand: it reports FAULT, names both profiles once, and sends no setpoint.

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>

#include "support/process.hpp"
#include "teleop/core/time.hpp"
#include "teleop/dds/participant.hpp"

namespace teleop::testing {
namespace {

using namespace std::chrono_literals;

struct StateRecord {
  HandStatus status;
  std::uint64_t applied;
  std::int64_t origin;
  std::vector<double> joints;
};

struct CommandRecord {
  MappingMode mode;
  std::int64_t origin;
  std::vector<double> joints;
};

/// A domain of its own, and a record of every hand state and hand command on it.
class AdaptHand : public ::testing::Test {
 protected:
  AdaptHand()
      : participant_({domain_.id(), "", "adapt-hand-test"}),
        state_reader_(
            participant_, dds::kHandState,
            [this](const HandState& s, const dds::SampleMeta&) {
              const std::lock_guard lock(mutex_);
              states_.push_back({s.status(), s.applied_command_seq(), s.header().origin_stamp_ns(),
                                 std::vector<double>(s.joints().begin(), s.joints().end())});
            }),
        command_reader_(participant_, dds::kHandCommand,
                        [this](const HandCommand& c, const dds::SampleMeta&) {
                          const std::lock_guard lock(mutex_);
                          commands_[c.header().seq()] = {
                              c.mode(), c.header().origin_stamp_ns(),
                              std::vector<double>(c.joints().begin(), c.joints().end())};
                        }) {}

  /// The CAN section of both ends: SocketCAN when the environment names a device.
  std::string config(const std::string& name) const {
    const std::string path = temp_path(name);
    std::ofstream out(path);
    if (const char* device = std::getenv("TELEOP_TEST_CAN_DEVICE")) {
      out << "can: {interface: socketcan, device: " << device << "}\n";
    }
    return path;
  }
  std::vector<std::string> with(std::vector<std::string> extra) const {
    extra.insert(extra.end(), {"--domain", domain_.str()});
    return extra;
  }
  std::vector<StateRecord> states() {
    const std::lock_guard lock(mutex_);
    return states_;
  }
  static nlohmann::json read_json(const std::string& path) {
    std::ifstream in(path);
    EXPECT_TRUE(in) << "no " << path;
    return in ? nlohmann::json::parse(in) : nlohmann::json::object();
  }

  TestDomain domain_;
  dds::Participant participant_;
  std::mutex mutex_;
  std::vector<StateRecord> states_;
  std::map<std::uint64_t, CommandRecord> commands_;  // by header.seq
  dds::Reader<HandStatePubSubType> state_reader_;
  dds::Reader<HandCommandPubSubType> command_reader_;
};

TEST_F(AdaptHand, TheGestureMappingDrivesTheSimulatedAdaptHandWithTwelveMotorCommands) {
  const std::string stats = temp_path("hand_server_stats.json");
  Process sim("teleop-hand-sim", with({"--hand", "adapt", "--config", config("sim.yaml")}));
  Process server("teleop-hand-server",
                 with({"--hand", "adapt", "--config", config("server.yaml"), "--stats", stats}));
  Process mapper("teleop-mapper", with({"--mapping", "gesture", "--config",
                                        source_dir() + "/config/mapping/adapt_manus.yaml"}));
  ASSERT_TRUE(eventually([&] { return state_reader_.matched() >= 1; }, 10s))
      << server.stderr_text();
  Process glove("teleop-glove", with({"--operator", "gesture", "--rate", "100", "--duration", "5",
                                      "--wait-readers", "2"}));
  ASSERT_EQ(glove.wait(scaled(30s)), 0) << glove.stderr_text();
  // The glove exits once the mapper acknowledged its samples; the server's state turns stale
  // once their commands stopped coming: the whole stream went through.
  const std::size_t at_end = states().size();
  EXPECT_TRUE(wait_until(
      [&] {
        const auto all = states();
        for (std::size_t i = at_end; i < all.size(); ++i) {
          if (all[i].status == HAND_STALE_COMMAND) return true;
        }
        return false;
      },
      5s, "a stale hand state after the glove's last sample"));
  EXPECT_EQ(mapper.stop(scaled(5s)), 0) << mapper.stderr_text();
  EXPECT_EQ(server.stop(scaled(5s)), 0) << server.stderr_text();
  EXPECT_EQ(sim.stop(scaled(5s)), 0) << sim.stderr_text();

  const std::lock_guard lock(mutex_);
  std::set<std::uint64_t> applied;  // commands the hand applied, seen in OK states
  double most_closed = 0.0;
  for (const StateRecord& s : states_) {
    ASSERT_EQ(s.joints.size(), 12u) << "a hand state that is not 12 ADAPT motors";
    for (double m : s.joints) {
      EXPECT_GE(m, 0.0);
      EXPECT_LE(m, 1.0);
    }
    if (s.status != HAND_OK || s.origin == 0) continue;
    for (double m : s.joints) most_closed = std::max(most_closed, m);
    const auto c = commands_.find(s.applied);
    if (c == commands_.end()) continue;  // published before this test's reader matched
    applied.insert(s.applied);
    EXPECT_EQ(c->second.mode, MODE_GESTURE);
    EXPECT_EQ(c->second.origin, s.origin) << "the state of command " << s.applied;
    ASSERT_EQ(c->second.joints.size(), 12u);
    for (double m : c->second.joints) {
      EXPECT_GE(m, 0.0);
      EXPECT_LE(m, 1.0);
    }
  }
  // 500 commands at 100 Hz: most reach the hand (discovery may cost the first few).
  EXPECT_GE(applied.size(), 200u) << "of " << commands_.size() << " commands";
  // The simulated servos follow: the grasps close the hand well beyond its open pose.
  EXPECT_GT(most_closed, 0.5);
  const nlohmann::json j = read_json(stats);
  EXPECT_EQ(j.value("hand_profile", ""), "adapt");
  EXPECT_EQ(j.value("refused", 1u), 0u) << j.dump();
  EXPECT_EQ(j.value("held_back_hand", 1u), 0u) << j.dump();
  EXPECT_GE(j.value("commands_sent", 0u), applied.size());
}

TEST_F(AdaptHand, AnSahServerOnTheBusOfAnAdaptHandIsAFaultAndSendsNoSetpoint) {
  const std::string stats = temp_path("hand_server_stats.json");
  Process sim("teleop-hand-sim", with({"--hand", "adapt", "--config", config("sim.yaml")}));
  Process server("teleop-hand-server", with({"--config", config("server.yaml"), "--stats", stats}));
  ASSERT_TRUE(eventually([&] { return state_reader_.matched() >= 1; }, 10s))
      << server.stderr_text();
  dds::Writer<HandCommandPubSubType> writer(participant_, dds::kHandCommand);
  ASSERT_TRUE(eventually([&] { return writer.matched() >= 1; }, 10s));
  // Valid SAH commands (13 joints in rad, joint mode): the server takes them, but the hand
  // on the bus is not an SAH, so none may reach it.
  for (std::uint64_t seq = 0; seq < 100; ++seq) {
    HandCommand c;
    c.header().seq(seq);
    c.header().stamp_ns(realtime_ns());
    c.header().origin_stamp_ns(realtime_ns());
    c.mode(MODE_JOINT);
    c.joints(std::vector<double>(13, 0.3));
    ASSERT_TRUE(writer.write(c));
    std::this_thread::sleep_for(10ms);  // not a wait: the commands' 100 Hz
  }
  ASSERT_TRUE(writer.wait_for_acknowledgments(scaled(5s).count() * 1'000'000))
      << "the hand server did not acknowledge the 100 commands";
  ASSERT_TRUE(eventually(
      [&] {
        for (const auto& s : states()) {
          if (s.status == HAND_FAULT) return true;
        }
        return false;
      },
      3s));
  EXPECT_EQ(server.stop(scaled(5s)), 0) << server.stderr_text();
  EXPECT_EQ(sim.stop(scaled(5s)), 0) << sim.stderr_text();

  for (const StateRecord& s : states()) {
    EXPECT_NE(s.status, HAND_OK);
    EXPECT_EQ(s.origin, 0) << "a state that carries an applied command";
    EXPECT_EQ(s.applied, 0u);
  }
  // One error line, naming the server's profile and the hand's.
  std::size_t mismatch_lines = 0;
  for (const std::string& line : lines_of(server.stderr_text())) {
    if (line.find("hand profile mismatch") == std::string::npos) continue;
    ++mismatch_lines;
    EXPECT_NE(line.find("'sah' (id 1: 13 joints in rad"), std::string::npos) << line;
    EXPECT_NE(line.find("'adapt' (id 2, 12 joints)"), std::string::npos) << line;
    EXPECT_NE(line.find("no setpoint is sent"), std::string::npos) << line;
  }
  EXPECT_EQ(mismatch_lines, 1u) << server.stderr_text();
  const nlohmann::json j = read_json(stats);
  EXPECT_EQ(j.value("commands_sent", 1u), 0u) << j.dump();
  // A hand of another profile is a FAULT: its setpoints are held back as at any fault.
  EXPECT_GE(j.value("held_back_fault", 0u), 50u) << j.dump();
  // The hand applied nothing (its own count).
  EXPECT_NE(sim.stderr_text().find("applied 0 commands"), std::string::npos) << sim.stderr_text();
}

}  // namespace
}  // namespace teleop::testing
