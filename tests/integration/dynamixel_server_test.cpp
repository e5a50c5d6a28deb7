// The hand server on a Dynamixel servo hand: teleop-hand-server --hand config/hands/leap.yaml
// (its hardware: dynamixel: section) drives the SIMULATED LEAP Hand's 16 servos
// (teleop-dynamixel-sim) over a real pseudo-terminal, commanded over real Fast DDS. The chain
// counts what a driver must never do; the server must read every position before a goal or
// torque, step no goal further than its speed limit allows even on a one-sample spike, confirm
// the commands it applied, and leave the torque off at exit.

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <mutex>
#include <nlohmann/json.hpp>
#include <regex>
#include <stdexcept>
#include <thread>
#include <utility>

#include "support/process.hpp"
#include "teleop/config/hand_profile.hpp"
#include "teleop/core/time.hpp"
#include "teleop/dds/participant.hpp"

namespace teleop::testing {
namespace {

using namespace std::chrono_literals;

class DynamixelServer : public ::testing::Test {
 protected:
  DynamixelServer()
      : profile_(config::load_hand_profile(profile_file())),
        participant_({domain_.id(), "", "dynamixel-server-test"}),
        state_reader_(participant_, dds::kHandState,
                      [this](const HandState& s, const dds::SampleMeta&) {
                        const std::lock_guard lock(mutex_);
                        states_.push_back(s);
                      }),
        writer_(participant_, dds::kHandCommand) {}

  /// config/hands/leap.yaml with the reply timeout of a pty under load: the SIMULATED chain is
  /// a thread of another process, which a loaded machine may not run within a servo's 5 ms
  /// (a real servo answers in microseconds); what the test checks does not depend on it.
  static std::string profile_file() {
    const std::string path = [] {
      std::ifstream in(source_dir() + "/config/hands/leap.yaml");
      std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      for (const auto& [from, to] : {std::pair<std::string, std::string>{"reply_timeout_ms: 5", "reply_timeout_ms: 100"},
                                     {"fault_after_cycles: 3", "fault_after_cycles: 20"}}) {
        const std::size_t at = text.find(from);
        if (at == std::string::npos) throw std::runtime_error("leap.yaml has no " + from);
        text.replace(at, from.size(), to);
      }
      const std::string out = temp_path("leap.yaml");
      std::ofstream(out) << text;
      return out;
    }();
    return path;
  }
  std::vector<std::string> with(std::vector<std::string> extra) const {
    extra.insert(extra.end(), {"--domain", domain_.str()});
    return extra;
  }
  std::vector<HandState> states() {
    const std::lock_guard lock(mutex_);
    return states_;
  }
  std::vector<double> middle() const {
    std::vector<double> v;
    for (const auto& j : profile_.joints) v.push_back(0.5 * (j.range.min + j.range.max));
    return v;
  }
  void send(const std::vector<double>& joints) {
    HandCommand c;
    c.header().seq(++seq_);
    c.header().stamp_ns(realtime_ns());
    c.header().origin_stamp_ns(realtime_ns());
    c.mode(MODE_JOINT);
    c.joints(joints);
    ASSERT_TRUE(writer_.write(c));
  }
  /// The number after `label` in the chain's exit line, e.g. "largest goal step 41 ticks".
  static long count_in(const std::string& text, const std::string& pattern) {
    std::smatch m;
    if (!std::regex_search(text, m, std::regex(pattern))) return -1;
    return std::stol(m[1]);
  }

  TestDomain domain_;
  hand::HandProfile profile_;
  dds::Participant participant_;
  std::mutex mutex_;
  std::vector<HandState> states_;
  dds::Reader<HandStatePubSubType> state_reader_;
  dds::Writer<HandCommandPubSubType> writer_;
  std::uint64_t seq_ = 0;
};

TEST_F(DynamixelServer, DrivesTheSimulatedLeapHandWithinItsSpeedLimitAndLeavesTorqueOff) {
  const std::string link = temp_path("leap-tty");
  const std::string stats = temp_path("stats.json");
  // The servos power up in the middle of their limits, not at the safe pose.
  Process chain("teleop-dynamixel-sim",
                {"--hand", profile_file(), "--link", link, "--start", "middle"});
  ASSERT_TRUE(eventually([&] { return chain.stderr_text().find("SIMULATED 16") != std::string::npos; },
                         10s))
      << chain.stderr_text();
  Process server("teleop-hand-server",
                 with({"--hand", profile_file(), "--device", link, "--stats", stats}));
  ASSERT_TRUE(eventually([&] { return state_reader_.matched() >= 1 && writer_.matched() >= 1; }, 15s))
      << server.stderr_text();
  // The hand reports where it is before anything is commanded.
  ASSERT_TRUE(eventually([&] { return !states().empty() && states().back().joints().size() == 16; },
                         10s))
      << server.stderr_text();

  // Hold the middle pose at 100 Hz, with one spike: every joint at its maximum for one sample.
  const std::vector<double> mid = middle();
  std::vector<double> spike;
  for (const auto& j : profile_.joints) spike.push_back(j.range.max);
  for (int i = 0; i < 200; ++i) {
    send(i == 100 ? spike : mid);
    std::this_thread::sleep_for(10ms);  // not a wait: the commands' 100 Hz
  }
  ASSERT_TRUE(eventually(
      [&] {
        for (const HandState& s : states()) {
          if (s.status() == HAND_OK && s.applied_command_seq() > 150) return true;
        }
        return false;
      },
      10s))
      << server.stderr_text();
  EXPECT_EQ(server.stop(scaled(10s)), 0) << server.stderr_text();
  EXPECT_EQ(chain.stop(scaled(5s)), 0) << chain.stderr_text();

  const std::string out = chain.stderr_text();
  EXPECT_EQ(count_in(out, R"((\d+) goals and \d+ torque enables before)"), 0) << out;
  EXPECT_EQ(count_in(out, R"((\d+) torque enables before)"), 0) << out;
  EXPECT_EQ(count_in(out, R"((\d+) goals outside the limits)"), 0) << out;
  EXPECT_EQ(count_in(out, R"((\d+) servos with torque on at exit)"), 0) << out;
  // The bound, from the profile: one setpoint moves a joint at most max_speed (5 rad/s) x the
  // server's speed_limit_max_interval_ms (50 ms) = 0.25 rad, 163 ticks at 651.9 ticks/rad;
  // the servo may still lag the previous goal by up to one such step: 2 x 163 ticks. Without
  // the limit the spike's goal steps up to (max - middle) = 1.27 rad (830 ticks).
  const double ticks_per_rad = 651.8986;
  const double bound = 2.0 * 5.0 * 0.050 * ticks_per_rad;
  const long largest = count_in(out, R"(largest goal step (\d+) ticks)");
  ASSERT_GE(largest, 0) << out;
  EXPECT_LE(largest, bound) << out;

  // The measured joints came to the commanded middle pose (within 0.05 rad).
  const std::vector<HandState> all = states();
  ASSERT_FALSE(all.empty());
  const HandState& last_ok = [&]() -> const HandState& {
    for (auto it = all.rbegin(); it != all.rend(); ++it) {
      if (it->status() == HAND_OK) return *it;
    }
    return all.back();
  }();
  ASSERT_EQ(last_ok.joints().size(), 16u);
  for (std::size_t j = 0; j < 16; ++j) EXPECT_NEAR(last_ok.joints()[j], mid[j], 0.05) << "joint " << j;
  // The spike was cut, and counted.
  std::uint64_t speed_limited = 0;
  for (const HandState& s : all) speed_limited = std::max(speed_limited, s.speed_limited());
  EXPECT_GE(speed_limited, 16u);
  EXPECT_NE(server.stderr_text().find("Dynamixel chain on " + link), std::string::npos)
      << server.stderr_text();
}

TEST_F(DynamixelServer, AChainThatLacksAServoIsRefusedNamingIt) {
  // The ADAPT-style 12-servo profile's chain against the server of the 16-servo LEAP Hand.
  const std::string link = temp_path("adapt-tty");
  Process chain("teleop-dynamixel-sim",
                {"--hand", source_dir() + "/config/hands/adapt_dynamixel.yaml", "--link", link});
  ASSERT_TRUE(eventually([&] { return chain.stderr_text().find("SIMULATED 12") != std::string::npos; },
                         10s))
      << chain.stderr_text();
  Process server("teleop-hand-server", with({"--hand", profile_file(), "--device", link}));
  const auto code = server.wait(scaled(20s));
  ASSERT_TRUE(code.has_value()) << "the server did not exit: " << server.stderr_text();
  EXPECT_NE(*code, 0);
  EXPECT_EQ(chain.stop(scaled(5s)), 0) << chain.stderr_text();
  // No goal and no torque reached any servo of the wrong chain.
  const std::string out = chain.stderr_text();
  EXPECT_EQ(count_in(out, R"((\d+) goals and \d+ torque enables before)"), 0) << out;
  EXPECT_EQ(count_in(out, R"((\d+) servos with torque on at exit)"), 0) << out;
  EXPECT_NE(server.stderr_text().find("id"), std::string::npos) << server.stderr_text();
}

}  // namespace
}  // namespace teleop::testing
