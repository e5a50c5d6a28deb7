// The hand server's fail-safe behaviour over the simulated CAN bus (UDP loopback), with the
// simulated hand injecting faults: command deadline missed, heartbeat lost, bus-off, frame
// drops, and commands that must never move the hand. With TELEOP_TEST_CAN_DEVICE=vcan0 the
// same tests run over SocketCAN (tests/vcan runs them so inside a VM; bus-off needs a
// controller, which vcan has not, so that one is filtered out there).

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <limits>
#include <mutex>
#include <optional>
#include <regex>
#include <thread>

#include "support/process.hpp"
#include "teleop/core/time.hpp"
#include "teleop/dds/participant.hpp"

namespace teleop::testing {
namespace {

using namespace std::chrono_literals;

struct StateRecord {
  std::int64_t t_ns;  // CLOCK_MONOTONIC at reception
  HandStatus status;
  std::uint64_t applied;
  std::int64_t origin;
  std::vector<double> joints;
};

/// A hand pipeline on a domain of its own, and a record of every hand state.
class HandFaults : public ::testing::Test {
 protected:
  HandFaults()
      : participant_({domain_.id(), "", "hand-faults-test"}),
        reader_(participant_, dds::kHandState, [this](const HandState& s, const dds::SampleMeta&) {
          command_writers_ = s.command_writers();
          const std::lock_guard lock(mutex_);
          states_.push_back({monotonic_ns(), s.status(), s.applied_command_seq(),
                             s.header().origin_stamp_ns(),
                             std::vector<double>(s.joints().begin(), s.joints().end())});
        }) {}

  /// The CAN section every end gets: SocketCAN when the environment names a device.
  static std::string can_yaml() {
    const char* device = std::getenv("TELEOP_TEST_CAN_DEVICE");
    if (device == nullptr) return "";
    return std::string("can: {interface: socketcan, device: ") + device + "}\n";
  }
  std::vector<std::string> common() const { return {"--domain", domain_.str()}; }
  /// Arguments of the simulated hand.
  std::vector<std::string> sim_args(std::vector<std::string> extra) {
    const std::string path = temp_path("hand_sim.yaml");
    std::ofstream(path) << can_yaml();
    extra.insert(extra.end(), {"--config", path});
    return with(extra);
  }
  std::vector<std::string> with(std::vector<std::string> extra) const {
    auto args = common();
    args.insert(args.end(), extra.begin(), extra.end());
    return args;
  }
  std::string server_config(const std::string& yaml) {
    const std::string path = temp_path("hand_server.yaml");
    std::ofstream(path) << can_yaml() << yaml;
    return path;
  }
  bool saw(HandStatus status, std::int64_t after_ns = 0) {
    const std::lock_guard lock(mutex_);
    for (const auto& s : states_) {
      if (s.status == status && s.t_ns >= after_ns) return true;
    }
    return false;
  }
  std::vector<StateRecord> states() {
    const std::lock_guard lock(mutex_);
    return states_;
  }
  /// How many states of each status arrived after `after_ns`: what a failure prints.
  std::string status_counts(std::int64_t after_ns = 0) {
    static constexpr const char* kNames[] = {"NO_COMMAND", "OK",    "STALE_COMMAND", "SAFE_POSE",
                                             "FAULT",      "BUS_OFF", "UNCONFIRMED"};
    std::size_t counts[7] = {};
    const std::lock_guard lock(mutex_);
    for (const auto& s : states_) {
      if (s.t_ns >= after_ns && static_cast<std::size_t>(s.status) < 7) ++counts[s.status];
    }
    std::string out = "states seen:";
    for (std::size_t i = 0; i < 7; ++i) {
      if (counts[i] != 0) out += std::string(" ") + kNames[i] + " " + std::to_string(counts[i]);
    }
    return out + "\n";
  }
  void wait_for_server() {
    ASSERT_TRUE(eventually([&] { return reader_.matched() >= 1; }, 10s));
  }

  TestDomain domain_;
  dds::Participant participant_;
  std::mutex mutex_;
  std::vector<StateRecord> states_;
  std::atomic<std::uint32_t> command_writers_{0};  // of the latest state
  dds::Reader<HandStatePubSubType> reader_;
};

TEST_F(HandFaults, MissedCommandsHoldThenRampToTheSafePoseAndANewCommandResumes) {
  const std::string cfg = server_config(
      "command_timeout_ms: 200\nsafe_pose_after_ms: 300\nsafe_pose_speed_rad_s: 4.0\n");
  Process sim("teleop-hand-sim", sim_args({}));
  Process server("teleop-hand-server", with({"--config", cfg}));
  Process mapper("teleop-mapper", with({}));
  wait_for_server();
  {
    Process glove("teleop-glove", with({"--duration", "2"}));
    ASSERT_EQ(glove.wait(scaled(10s)), 0) << glove.stderr_text();
  }
  const std::int64_t stopped = monotonic_ns();
  ASSERT_TRUE(eventually([&] { return saw(HAND_STALE_COMMAND, stopped); }, 2s));
  ASSERT_TRUE(eventually([&] { return saw(HAND_SAFE_POSE, stopped); }, 2s));
  // The ramp reaches the safe pose (all zeros, clamped into the ranges): 1.6 rad at 4 rad/s.
  EXPECT_TRUE(wait_until(
      [&] {
        const auto all = states();
        if (all.empty() || all.back().status != HAND_SAFE_POSE || all.back().joints.size() != 13)
          return false;
        for (double j : all.back().joints) {
          if (std::abs(j) > 0.02) return false;
        }
        return true;
      },
      5s, "a safe-pose state at the safe pose (every joint within 0.02 rad of 0)"));
  {
    const auto all = states();
    ASSERT_FALSE(all.empty());
    const auto& last = all.back();
    EXPECT_EQ(last.status, HAND_SAFE_POSE);
    ASSERT_EQ(last.joints.size(), 13u);
    for (std::size_t j = 0; j < 13; ++j) EXPECT_NEAR(last.joints[j], 0.0, 0.02) << "joint " << j;
    // STALE_COMMAND comes before SAFE_POSE, never the other way round.
    std::int64_t first_stale = std::numeric_limits<std::int64_t>::max(), first_safe = first_stale;
    for (const auto& s : all) {
      if (s.t_ns < stopped) continue;
      if (s.status == HAND_STALE_COMMAND) first_stale = std::min(first_stale, s.t_ns);
      if (s.status == HAND_SAFE_POSE) first_safe = std::min(first_safe, s.t_ns);
    }
    EXPECT_LT(first_stale, first_safe);
  }
  const std::int64_t resumed = monotonic_ns();
  Process glove("teleop-glove", with({"--duration", "1.5"}));
  EXPECT_TRUE(eventually([&] { return saw(HAND_OK, resumed); }, 5s)) << "no resume after the safe pose";
  EXPECT_EQ(glove.wait(scaled(10s)), 0) << glove.stderr_text();
  EXPECT_EQ(mapper.stop(2s), 0) << mapper.stderr_text();
  EXPECT_EQ(server.stop(2s), 0) << server.stderr_text();
  EXPECT_EQ(sim.stop(2s), 0) << sim.stderr_text();
}

TEST_F(HandFaults, LostHandHeartbeatIsAFault) {
  Process sim("teleop-hand-sim", sim_args({"--stop-heartbeat-after", "1"}));
  Process server("teleop-hand-server", with({"--config", server_config("")}));
  wait_for_server();
  const std::int64_t start = monotonic_ns();
  ASSERT_TRUE(eventually([&] { return saw(HAND_NO_COMMAND); }, 3s));
  // 1 s of heartbeats, then the 500 ms timeout.
  EXPECT_TRUE(eventually([&] { return saw(HAND_FAULT, start + 1000 * kNsPerMs); }, 4s));
  EXPECT_EQ(server.stop(2s), 0) << server.stderr_text();
  EXPECT_EQ(sim.stop(2s), 0) << sim.stderr_text();
}

TEST_F(HandFaults, BusOffStopsTheSetpointsAndTheControllerRestartResumesThem) {
  Process sim("teleop-hand-sim", sim_args({"--bus-off-at", "2.5", "--bus-off-for", "0.6"}));
  Process server("teleop-hand-server", with({"--config", server_config("")}));
  Process mapper("teleop-mapper", with({}));
  wait_for_server();
  Process glove("teleop-glove", with({"--duration", "5"}));
  ASSERT_TRUE(eventually([&] { return saw(HAND_BUS_OFF); }, 6s));
  ASSERT_TRUE(eventually([&] {
    const auto all = states();
    bool off = false;
    for (const auto& s : all) {
      off = off || s.status == HAND_BUS_OFF;
      if (off && s.status == HAND_OK) return true;
    }
    return false;
  }, 4s)) << "no recovery after the controller restart";
  ASSERT_EQ(glove.wait(scaled(10s)), 0) << glove.stderr_text();
  EXPECT_EQ(mapper.stop(2s), 0) << mapper.stderr_text();
  EXPECT_EQ(server.stop(2s), 0) << server.stderr_text();
  EXPECT_EQ(sim.stop(2s), 0) << sim.stderr_text();
  // While bus-off the server sends nothing. Setpoints it sent before it read the bus-off frame
  // may still be applied and confirmed in the first BUS_OFF states (how many depends on how
  // late the server's CAN thread ran); after that the applied command stays what it was for
  // the rest of the window. A server that kept sending would move it about 100 times a second.
  const auto all = states();
  constexpr std::int64_t kInFlightNs = 250 * kNsPerMs;
  std::int64_t off_since = 0;
  std::optional<std::uint64_t> settled;
  std::size_t after_settle = 0;
  for (const auto& s : all) {
    if (s.status == HAND_BUS_OFF && off_since == 0) off_since = s.t_ns;
    if (off_since == 0) continue;
    if (s.status != HAND_BUS_OFF) break;
    if (s.origin == 0 || s.t_ns < off_since + kInFlightNs) continue;
    ++after_settle;
    if (!settled) settled = s.applied;
    EXPECT_EQ(s.applied, *settled) << "a command reached the hand while the bus was off, "
                                   << (s.t_ns - off_since) / kNsPerMs << " ms into it";
  }
  ASSERT_GT(after_settle, 10u) << "too few states late in the 0.6 s bus-off to check it";
  // And the server says so: the commands of the window were held back, not sent.
  const std::string err = server.stderr_text();
  const std::size_t at = err.find(" held back while bus-off");
  ASSERT_NE(at, std::string::npos) << err;
  const std::size_t from = err.rfind(' ', at - 1) + 1;
  EXPECT_GE(std::stoul(err.substr(from, at - from)), 20u) << err;
}

TEST_F(HandFaults, DroppedFramesNeverApplyAPartialVector) {
  Process sim("teleop-hand-sim", sim_args({"--drop-frames", "2", "--drop-after-commands", "50"}));
  Process server("teleop-hand-server", with({"--config", server_config("")}));
  Process mapper("teleop-mapper", with({}));
  wait_for_server();
  Process glove("teleop-glove", with({"--duration", "4"}));
  ASSERT_EQ(glove.wait(scaled(10s)), 0) << glove.stderr_text();
  // The glove exits once the mapper acknowledged its samples; the server's state turns stale
  // once their commands stopped coming: the whole stream went through.
  const std::int64_t glove_done = monotonic_ns();
  EXPECT_TRUE(wait_until([&] { return saw(HAND_STALE_COMMAND, glove_done); }, 5s,
                         "a stale hand state after the glove's last sample"));
  EXPECT_EQ(mapper.stop(2s), 0) << mapper.stderr_text();
  EXPECT_EQ(server.stop(2s), 0) << server.stderr_text();
  EXPECT_EQ(sim.stop(2s), 0) << sim.stderr_text();
  // The command whose segments were lost is missing from the applied sequence; the ones
  // around it arrive whole, and the stream goes on.
  std::vector<std::uint64_t> applied;
  for (const auto& s : states()) {
    if (s.origin != 0 && (applied.empty() || applied.back() != s.applied)) applied.push_back(s.applied);
  }
  ASSERT_GT(applied.size(), 100u);
  std::size_t gaps = 0;
  for (std::size_t i = 1; i < applied.size(); ++i) gaps += applied[i] > applied[i - 1] + 1 ? 1 : 0;
  EXPECT_GE(gaps, 1u) << "2 dropped frames must cost at least one command";
  EXPECT_LE(gaps, 2u);
  EXPECT_NE(sim.stderr_text().find("2 frames dropped by fault injection"), std::string::npos)
      << sim.stderr_text();
}

TEST_F(HandFaults, GarbageCommandsNeverReachTheHand) {
  Process sim("teleop-hand-sim", sim_args({}));
  Process server("teleop-hand-server", with({"--config", server_config("")}));
  wait_for_server();
  dds::Writer<HandCommandPubSubType> writer(participant_, dds::kHandCommand);
  ASSERT_TRUE(eventually([&] { return writer.matched() >= 1; }, 10s));
  ASSERT_TRUE(wait_until([&] { return command_writers_ >= 1; }, 10s,
                         "a hand state counting this test's command writer"));
  const auto send = [&](std::uint64_t seq, std::vector<double> joints) {
    HandCommand c;
    c.header().seq(seq);
    c.header().stamp_ns(realtime_ns());
    c.header().origin_stamp_ns(realtime_ns());
    c.joints(joints);
    ASSERT_TRUE(writer.write(c));
    std::this_thread::sleep_for(20ms);  // not a wait: 50 Hz, each command a setpoint of its own
  };
  const std::vector<double> good(13, 0.3);
  std::vector<double> nan = good;
  nan[5] = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> huge = good;
  huge[5] = 50.0;  // finite but far beyond the joint range: saturated, never passed on
  send(0, good);
  send(1, nan);                         // refused
  send(2, std::vector<double>(12, 0));  // refused: 12 joints
  send(3, huge);
  send(4, good);
  ASSERT_TRUE(eventually([&] {
    for (const auto& s : states()) {
      if (s.applied == 4 && s.origin != 0) return true;
    }
    return false;
  }, 3s));
  for (const auto& s : states()) {
    if (s.origin == 0) continue;
    EXPECT_NE(s.applied, 1u) << "the NaN command was applied";
    EXPECT_NE(s.applied, 2u) << "the 12-joint command was applied";
    for (double v : s.joints) EXPECT_LE(v, 1.5708 + 1e-3);
  }
  EXPECT_EQ(server.stop(2s), 0) << server.stderr_text();
  EXPECT_EQ(sim.stop(2s), 0) << sim.stderr_text();
}

// A flood of commands (as a flood of glove datagrams makes one, at any rate the writer can)
// puts at most the profile's max_command_rate_hz setpoints a second on the bus, counted by the
// hand at the far end; the newest command wins and the rest are counted as dropped. A profile
// of 200 Hz makes the bound far below what the flood offers (tens of thousands a second).
TEST_F(HandFaults, ACommandFloodPutsAtMostTheProfilesRateOnTheBus) {
  const std::string profile = temp_path("sah_200hz.yaml");
  {
    std::ifstream in(source_dir() + "/config/hands/sah.yaml");
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string key = "max_command_rate_hz: 1000";
    const std::size_t at = text.find(key);
    ASSERT_NE(at, std::string::npos) << "sah.yaml has no " << key;
    text.replace(at, key.size(), "max_command_rate_hz: 200");
    std::ofstream(profile) << text;
  }
  Process sim("teleop-hand-sim", sim_args({}));
  // No stale spell while the test runs: only the flood's setpoints reach the hand.
  Process server("teleop-hand-server",
                 with({"--hand", profile, "--config", server_config("command_timeout_ms: 60000\n")}));
  wait_for_server();
  dds::Writer<HandCommandPubSubType> writer(participant_, dds::kHandCommand);
  ASSERT_TRUE(eventually([&] { return writer.matched() >= 1; }, 10s));
  ASSERT_TRUE(eventually([&] { return !states().empty(); }, 10s));  // the hand reported its joints
  const std::uint64_t n = 20000;
  const std::int64_t start = monotonic_ns();
  for (std::uint64_t seq = 1; seq <= n; ++seq) {
    HandCommand c;
    c.header().seq(seq);
    c.header().stamp_ns(realtime_ns());
    c.header().origin_stamp_ns(realtime_ns());
    c.joints(std::vector<double>(13, seq % 2 == 0 ? 0.2 : 0.4));
    ASSERT_TRUE(writer.write(c));
  }
  // The flood is over for the bus when the hand applied the last command (the newest wins).
  std::int64_t end = 0;
  ASSERT_TRUE(eventually([&] {
    for (const auto& s : states()) {
      if (s.applied == n && s.origin != 0) {
        end = s.t_ns;
        return true;
      }
    }
    return false;
  }, 20s)) << status_counts();
  EXPECT_EQ(server.stop(scaled(5s)), 0) << server.stderr_text();
  EXPECT_EQ(sim.stop(scaled(5s)), 0) << sim.stderr_text();
  const auto number = [](const std::string& text, const std::string& pattern) -> long {
    std::smatch m;
    return std::regex_search(text, m, std::regex(pattern)) ? std::stol(m[1]) : -1;
  };
  const long applied = number(sim.stderr_text(), R"(applied (\d+) commands)");
  ASSERT_GE(applied, 1) << sim.stderr_text();
  const double window_s = static_cast<double>(end - start) * 1e-9;
  // 20 ms of the rate at once (the token bucket: 4 at 200 Hz), then one each 1/200 s.
  EXPECT_LE(applied, 4 + static_cast<long>(200.0 * window_s) + 1)
      << applied << " setpoints on the bus in " << window_s << " s";
  const long dropped = number(server.stderr_text(), R"((\d+) dropped by the rate limit)");
  EXPECT_GT(dropped, 0) << server.stderr_text();
}

// A second hand server left running on the same SocketCAN bus: the hand cannot tell the two
// hosts' setpoints apart, so neither may command it (docs/can-protocol.md, "One host per
// bus"). Only on a real CAN stack (tests/vcan runs it on vcan0 in a VM): on the simulated
// UDP bus a second server cannot even bind its port.
TEST_F(HandFaults, TwoServersOnOneCanBusNeitherCommandsTheHand) {
  if (std::getenv("TELEOP_TEST_CAN_DEVICE") == nullptr) {
    GTEST_SKIP() << "needs SocketCAN (TELEOP_TEST_CAN_DEVICE; ctest -L vcan runs it in a VM)";
  }
  // The other host counts for hand_heartbeat_timeout_ms after its last heartbeat: 500 ms
  // at the VM's slowed time (TELEOP_TEST_TIMEOUT_SCALE), where a 100 ms heartbeat slips.
  // So are the confirmation window (a setpoint's round trip through the hand) and the
  // simulated hand's wait for a host heartbeat: at their real-time defaults (100 ms, 500 ms)
  // a VM under load saw UNCONFIRMED and "host heartbeat lost" the whole run and never OK.
  const std::int64_t window_ms = scaled(500ms).count();
  const std::string cfg = server_config(
      "hand_heartbeat_timeout_ms: " + std::to_string(window_ms) + "\napply_timeout_ms: " +
      std::to_string(scaled(100ms).count()) + "\n");
  const std::string sim_cfg = temp_path("hand_sim_slow.yaml");
  std::ofstream(sim_cfg) << can_yaml() << "host_timeout_ms: " << window_ms << "\n";
  Process sim("teleop-hand-sim", with({"--config", sim_cfg}));
  Process first("teleop-hand-server", with({"--config", cfg}));
  wait_for_server();
  dds::Writer<HandCommandPubSubType> writer(participant_, dds::kHandCommand);
  ASSERT_TRUE(eventually([&] { return writer.matched() >= 1; }, 10s));
  std::uint64_t seq = 0;
  const auto stream_for = [&](std::chrono::milliseconds d) {
    const auto end = std::chrono::steady_clock::now() + d;
    while (std::chrono::steady_clock::now() < end) {
      HandCommand c;
      c.header().seq(seq++);
      c.header().stamp_ns(realtime_ns());
      c.header().origin_stamp_ns(realtime_ns());
      c.joints(std::vector<double>(13, 0.3));
      ASSERT_TRUE(writer.write(c));
      std::this_thread::sleep_for(20ms);  // not a wait: the commands' 50 Hz
    }
  };
  stream_for(scaled(2s));
  ASSERT_TRUE(saw(HAND_OK)) << status_counts() << first.stderr_text() << sim.stderr_text();
  Process second("teleop-hand-server", with({"--config", cfg, "--name", "second"}));
  ASSERT_TRUE(eventually([&] { return writer.matched() >= 2; }, 10s));
  const std::int64_t both = monotonic_ns();
  stream_for(scaled(3s));
  // Once each has heard the other's heartbeat (100 ms), no state of either says OK.
  const std::int64_t settled = both + scaled(1s).count() * 1'000'000;
  std::size_t faults = 0;
  for (const auto& s : states()) {
    if (s.t_ns < settled) continue;
    EXPECT_NE(s.status, HAND_OK) << "a server said OK while another host was on the bus";
    faults += s.status == HAND_FAULT ? 1 : 0;
  }
  EXPECT_GT(faults, 0u);
  EXPECT_EQ(second.stop(scaled(2s)), 0);
  EXPECT_NE(second.stderr_text().find("another host (session"), std::string::npos)
      << second.stderr_text();
  // The first resumes once the other's heartbeats are gone (the window) and the hand has
  // taken its numbers again (up to 128 stale ones).
  const std::int64_t alone = monotonic_ns();
  stream_for(scaled(4s));
  EXPECT_TRUE(saw(HAND_OK, alone + (window_ms + 100) * 1'000'000))
      << status_counts(alone) << first.stderr_text() << sim.stderr_text();
  EXPECT_EQ(first.stop(scaled(2s)), 0);
  EXPECT_NE(first.stderr_text().find("another host (session"), std::string::npos)
      << first.stderr_text();
  EXPECT_EQ(sim.stop(scaled(2s)), 0);
}

}  // namespace
}  // namespace teleop::testing
