// Paper 2's claim that a new hand needs only new waypoints, on a Dynamixel servo hand: the
// SIMULATED chain of the 12-servo ADAPT-style profile (teleop-dynamixel-sim --hand
// config/hands/adapt_dynamixel.yaml on a real pseudo-terminal) behind teleop-hand-server's
// dynamixel backend. teleop-waypoints, typed at under a pseudo-terminal, moves the servos and
// records the 18 waypoints; teleop-mapper's gesture mapping, driven by teleop-glove's SIMULATED
// gesture operator, then plays exactly those waypoints on the chain. And the shipped
// config/hands/adapt_dynamixel_waypoints.yaml is what the tool records on the chain from the
// paper's waypoints.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <mutex>
#include <optional>
#include <regex>
#include <stdexcept>
#include <thread>
#include <utility>

#include "support/process.hpp"
#include "support/pty.hpp"
#include "teleop/config/learned_config.hpp"
#include "teleop/config/mapping_config.hpp"
#include "teleop/dds/participant.hpp"
#include "teleop/gesture/gesture.hpp"
#include "teleop/waypoints/editor.hpp"

namespace teleop::testing {
namespace {

using namespace std::chrono_literals;

struct CommandRecord {
  std::uint64_t seq;
  std::string source;
  std::int32_t gesture;
  double progress;
  std::vector<double> joints;
};

class DynamixelWaypoints : public ::testing::Test {
 protected:
  DynamixelWaypoints()
      : participant_({domain_.id(), "", "dynamixel-waypoints-test"}),
        state_reader_(participant_, dds::kHandState,
                      [this](const HandState& s, const dds::SampleMeta&) {
                        const std::lock_guard lock(mutex_);
                        states_.push_back(s);
                      }),
        command_reader_(
            participant_, dds::kHandCommand, [this](const HandCommand& c, const dds::SampleMeta&) {
              const std::lock_guard lock(mutex_);
              commands_.push_back({c.header().seq(), c.header().source().c_str(), c.grasp_type(),
                                   c.progress(),
                                   std::vector<double>(c.joints().begin(), c.joints().end())});
            }) {}

  /// config/hands/adapt_dynamixel.yaml with the reply timeout of a pty under load (the
  /// SIMULATED chain is a thread of another process; a real servo answers in microseconds).
  static std::string profile_file() {
    std::ifstream in(source_dir() + "/config/hands/adapt_dynamixel.yaml");
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    for (const auto& [from, to] :
         {std::pair<std::string, std::string>{"reply_timeout_ms: 5", "reply_timeout_ms: 100"},
          {"fault_after_cycles: 3", "fault_after_cycles: 20"}}) {
      const std::size_t at = text.find(from);
      if (at == std::string::npos) throw std::runtime_error("adapt_dynamixel.yaml has no " + from);
      text.replace(at, from.size(), to);
    }
    const std::string out = temp_path("adapt_dynamixel.yaml");
    std::ofstream(out) << text;
    return out;
  }
  std::vector<std::string> with(std::vector<std::string> extra) const {
    extra.insert(extra.end(), {"--domain", domain_.str()});
    return extra;
  }
  /// The SIMULATED chain and the hand server on it, the hand measured.
  void start_hand() {
    const std::string link = temp_path("adapt-tty");
    chain_.emplace("teleop-dynamixel-sim",
                   std::vector<std::string>{"--hand", profile_file(), "--link", link});
    ASSERT_TRUE(eventually(
        [&] { return chain_->stderr_text().find("SIMULATED 12") != std::string::npos; }, 10s))
        << chain_->stderr_text();
    server_.emplace("teleop-hand-server", with({"--hand", profile_file(), "--device", link}));
    ASSERT_TRUE(
        eventually([&] { return last_state() && last_state()->joints().size() == 12; }, 20s))
        << server_->stderr_text();
  }
  std::optional<HandState> last_state() {
    const std::lock_guard lock(mutex_);
    if (states_.empty()) return std::nullopt;
    return states_.back();
  }
  std::vector<HandState> states() {
    const std::lock_guard lock(mutex_);
    return states_;
  }
  std::vector<CommandRecord> commands() {
    const std::lock_guard lock(mutex_);
    return commands_;
  }
  /// The chain's exit line's count after `pattern`'s group.
  static long count_in(const std::string& text, const std::string& pattern) {
    std::smatch m;
    if (!std::regex_search(text, m, std::regex(pattern))) return -1;
    return std::stol(m[1]);
  }
  void stop_hand() {
    EXPECT_EQ(server_->stop(scaled(10s)), 0) << server_->stderr_text();
    EXPECT_EQ(chain_->stop(scaled(5s)), 0) << chain_->stderr_text();
    const std::string out = chain_->stderr_text();
    EXPECT_EQ(count_in(out, R"((\d+) goals and \d+ torque enables before)"), 0) << out;
    EXPECT_EQ(count_in(out, R"((\d+) goals outside the limits)"), 0) << out;
    EXPECT_EQ(count_in(out, R"((\d+) servos with torque on at exit)"), 0) << out;
  }

  TestDomain domain_;
  dds::Participant participant_;
  std::mutex mutex_;
  std::vector<HandState> states_;
  std::vector<CommandRecord> commands_;
  dds::Reader<HandStatePubSubType> state_reader_;
  dds::Reader<HandCommandPubSubType> command_reader_;
  std::optional<Process> chain_, server_;
};

/// At each of the 18 waypoints: `per_waypoint`, then the next level (w); the next gesture (g)
/// after six.
std::string every_waypoint(const std::string& per_waypoint) {
  std::string keys;
  for (std::size_t g = 0; g < gesture::kGestures; ++g) {
    for (std::size_t l = 0; l < gesture::kWaypoints; ++l) keys += per_waypoint + "w";
    keys += 'g';
  }
  return keys;
}

waypoints::EditorConfig adapt_editor() {
  waypoints::EditorConfig c;
  c.min.fill(0.0);
  c.max.fill(1.0);
  return c;
}

TEST_F(DynamixelWaypoints, RecordsTheWaypointsOnTheChainAndTheGestureMappingPlaysThemThere) {
  start_hand();
  const std::string out = temp_path("my_hand_waypoints.yaml");
  PtyProcess tool("teleop-waypoints", with({"--hand", profile_file(), "--blank", "--out", out,
                                            "--name", "waypoints-lab"}));
  ASSERT_TRUE(tool.wait_for("publishing teleop/hand/command", 20s)) << tool.stderr_text();
  ASSERT_TRUE(eventually([&] { return !commands().empty(); }, 10s)) << tool.stderr_text();

  // The editor the tool runs, fed the same keys, from where the hand was.
  const std::vector<double> base = commands().front().joints;
  ASSERT_EQ(base.size(), 12u);
  waypoints::WaypointEditor expected(adapt_editor(), gesture::default_adapt_waypoints(), true);
  waypoints::KeyDecoder decoder;
  gesture::Motors start{};
  std::copy(base.begin(), base.end(), start.begin());
  expected.start_from(start);
  const auto both = [&](const std::string& keys) {
    tool.type(keys);
    for (const auto k : decoder.feed(keys.data(), keys.size())) expected.handle(k);
  };
  // Motor 4 up by 6 coarse steps: the servo's measured position gets there (2048 ticks a unit).
  both("4]]]]]]");
  const double m4 = expected.target()[4];
  ASSERT_TRUE(eventually(
      [&] {
        const auto s = last_state();
        return s && s->status() == HAND_OK && std::abs(s->joints()[4] - m4) < 0.002;
      },
      10s))
      << "servo of motor 4 at " << last_state()->joints()[4] << ", expected " << m4;
  // The 18 waypoints: at each, another motor one coarse step further, captured.
  std::string keys;
  for (std::size_t i = 0; i < gesture::kGestures * gesture::kWaypoints; ++i) {
    keys += "0123456789ab"[i % gesture::kMotors];
    keys += "]cw";
    if (i % gesture::kWaypoints == gesture::kWaypoints - 1) keys += 'g';
  }
  both(keys);
  ASSERT_EQ(expected.missing(), "");
  const std::size_t at = tool.mark();
  both("s");
  ASSERT_TRUE(tool.wait_for("written " + out + " (18 waypoints)", 5s, at))
      << tool.output().substr(at);
  both("q");
  ASSERT_EQ(tool.wait(scaled(5s)), 0) << tool.stderr_text();
  ASSERT_EQ(config::load_waypoints_file(out), expected.table());
  ASSERT_NE(expected.table(), gesture::default_adapt_waypoints());

  // The gesture mapping with those waypoints, on the same chain.
  const std::string mapping = temp_path("my_hand_mapping.yaml");
  std::ofstream(mapping) << "gesture:\n  model: " << source_dir()
                         << "/config/models/gesture_manus.model\n  waypoints_file: " << out << "\n";
  const std::size_t before = commands().size();
  Process mapper("teleop-mapper", with({"--mapping", "gesture", "--config", mapping}));
  Process glove("teleop-glove", with({"--operator", "gesture", "--rate", "100", "--duration", "4",
                                      "--wait-readers", "1"}));
  ASSERT_EQ(glove.wait(scaled(30s)), 0) << glove.stderr_text();
  ASSERT_TRUE(eventually([&] { return last_state()->applied_command_seq() > 0; }, 5s));
  EXPECT_EQ(mapper.stop(scaled(5s)), 0) << mapper.stderr_text();

  // Every mapper command is the playback of the recorded waypoints at its gesture and p.
  std::map<std::uint64_t, std::vector<double>> mapped;  // by seq
  std::size_t differing = 0;
  const std::vector<CommandRecord> all = commands();
  for (std::size_t i = before; i < all.size(); ++i) {
    const CommandRecord& c = all[i];
    if (c.source == "waypoints-lab") continue;
    ASSERT_GE(c.gesture, 1);
    ASSERT_LE(c.gesture, 3);
    const gesture::Motors want =
        gesture::playback(expected.table(), static_cast<gesture::Gesture>(c.gesture), c.progress);
    ASSERT_EQ(c.joints.size(), 12u);
    for (std::size_t m = 0; m < 12; ++m) EXPECT_EQ(c.joints[m], want[m]) << "seq " << c.seq;
    if (want != gesture::playback(gesture::default_adapt_waypoints(),
                                  static_cast<gesture::Gesture>(c.gesture), c.progress)) {
      ++differing;
    }
    mapped[c.seq] = c.joints;
  }
  ASSERT_GT(mapped.size(), 200u) << "mapper commands seen (4 s at 100 Hz)";
  EXPECT_EQ(differing, mapped.size())
      << "commands that would be the same with the paper's waypoints";
  // And the servos followed: states applying the mapper's commands, the hand closing.
  std::size_t applied = 0;
  double most_closed = 0.0;
  for (const HandState& s : states()) {
    if (s.status() != HAND_OK || mapped.count(s.applied_command_seq()) == 0) continue;
    ++applied;
    for (double v : s.joints()) most_closed = std::max(most_closed, v);
  }
  EXPECT_GT(applied, 100u);
  EXPECT_GT(most_closed, 0.4) << "the grasps close the SIMULATED hand";
  stop_hand();
}

TEST_F(DynamixelWaypoints, TheShippedWaypointsAreWhatTheToolRecordsOnTheChain) {
  start_hand();
  const std::string out = temp_path("recorded.yaml");
  // From the paper's waypoints (the tool's default): at each, load it onto the hand, capture.
  PtyProcess tool("teleop-waypoints", with({"--hand", profile_file(), "--out", out}));
  ASSERT_TRUE(tool.wait_for("publishing teleop/hand/command", 20s)) << tool.stderr_text();
  tool.type(every_waypoint("lc"));
  const std::size_t at = tool.mark();
  tool.type("s");
  ASSERT_TRUE(tool.wait_for("written " + out + " (18 waypoints)", 5s, at))
      << tool.output().substr(at);
  tool.type("q");
  ASSERT_EQ(tool.wait(scaled(5s)), 0) << tool.stderr_text();
  const std::string shipped = source_dir() + "/config/hands/adapt_dynamixel_waypoints.yaml";
  EXPECT_EQ(config::load_waypoints_file(out), config::load_waypoints_file(shipped));
  // A mapping config that names the shipped file loads it.
  const std::string mapping = temp_path("mapping.yaml");
  std::ofstream(mapping) << "gesture:\n  model: " << source_dir()
                         << "/config/models/gesture_manus.model\n  waypoints_file: " << shipped
                         << "\n";
  EXPECT_EQ(config::load_mapping_config(mapping).learned.waypoints,
            config::load_waypoints_file(shipped));
  stop_hand();
}

}  // namespace
}  // namespace teleop::testing
