// A hand server that dies (SIGKILL) and is started again while the hand (teleop-hand-sim)
// and the command stream go on. The new server numbers its CAN setpoints from 0 again; the
// hand still remembers the old server's numbers. The new server's commands must be applied
// at once (the hand recognises the new host session), and teleop/hand/state must never say OK
// for a command the hand did not apply.

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <mutex>
#include <stop_token>
#include <string>
#include <thread>
#include <vector>

#include "support/process.hpp"
#include "teleop/core/time.hpp"
#include "teleop/dds/participant.hpp"

namespace teleop::testing {
namespace {

using namespace std::chrono_literals;

struct StateRecord {
  std::int64_t t_ns;  // CLOCK_MONOTONIC at reception
  std::string source;
  HandStatus status;
  std::uint64_t applied;
  std::int64_t origin;
  std::uint32_t command_writers;
};

constexpr std::int64_t kOrigin = 7'000'000'000;  // origin_stamp_ns of command seq 0, then +1
// Commands for the first server: the hand's last applied number is then 79, and the new
// server's numbers 0..79 are not newer than that (serial-number arithmetic).
constexpr std::uint64_t kFirstRunCommands = 80;

class HandServerRestart : public ::testing::Test {
 protected:
  HandServerRestart()
      : participant_({domain_.id(), "", "hand-restart-test"}),
        reader_(participant_, dds::kHandState,
                [this](const HandState& s, const dds::SampleMeta&) {
                  const std::lock_guard lock(mutex_);
                  states_.push_back({monotonic_ns(), s.header().source().to_string(), s.status(),
                                     s.applied_command_seq(), s.header().origin_stamp_ns(),
                                     s.command_writers()});
                }),
        writer_(participant_, dds::kHandCommand) {}

  /// The CAN section every end gets: SocketCAN when the environment names a device.
  static std::string can_yaml() {
    const char* device = std::getenv("TELEOP_TEST_CAN_DEVICE");
    if (device == nullptr) return "";
    return std::string("can: {interface: socketcan, device: ") + device + "}\n";
  }
  std::vector<std::string> args(std::vector<std::string> extra) const {
    std::vector<std::string> a = {"--domain", domain_.str()};
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  }
  void write(std::uint64_t seq) {
    HandCommand c;
    c.header().seq(seq);
    c.header().stamp_ns(realtime_ns());
    c.header().origin_stamp_ns(kOrigin + static_cast<std::int64_t>(seq));
    c.header().source("hand-restart-test");
    c.mode(MODE_JOINT);
    // Alternating, so that every command moves the hand.
    c.joints(std::vector<double>(13, seq % 2 == 0 ? 0.1 : 0.2));
    EXPECT_TRUE(writer_.write(c));
  }
  std::vector<StateRecord> states() {
    const std::lock_guard lock(mutex_);
    return states_;
  }
  bool saw(const std::string& source, HandStatus status) {
    for (const auto& s : states()) {
      if (s.source == source && s.status == status) return true;
    }
    return false;
  }

  TestDomain domain_;
  dds::Participant participant_;
  std::mutex mutex_;
  std::vector<StateRecord> states_;
  dds::Reader<HandStatePubSubType> reader_;
  dds::Writer<HandCommandPubSubType> writer_;
};

TEST_F(HandServerRestart, NeverReportsOkForCommandsTheHandDidNotApplyAndAppliesTheNewOnesAtOnce) {
  const std::string sim_cfg = temp_path("hand_sim.yaml");
  std::ofstream(sim_cfg) << can_yaml();
  const std::string server_cfg = temp_path("hand_server.yaml");
  // No safe-pose ramp of the first server between its last command and its death.
  std::ofstream(server_cfg) << can_yaml() << "safe_pose_after_ms: 600000\n";
  Process sim("teleop-hand-sim", args({"--config", sim_cfg}));
  auto first = std::make_unique<Process>(
      "teleop-hand-server", args({"--config", server_cfg, "--name", "hand-server-first"}));
  ASSERT_TRUE(eventually([&] { return writer_.matched() >= 1 && reader_.matched() >= 1; }, 10s));
  ASSERT_TRUE(wait_until(
      [&] {
        const auto all = states();
        return !all.empty() && all.back().command_writers >= 1;
      },
      10s, "a state of the first server counting this test's command writer"));

  // The first run: commands 0..79 at 100 Hz, all applied.
  for (std::uint64_t seq = 0; seq < kFirstRunCommands; ++seq) {
    write(seq);
    std::this_thread::sleep_for(10ms);  // not a wait: the commands' 100 Hz
  }
  ASSERT_TRUE(eventually(
      [&] {
        for (const auto& s : states()) {
          if (s.source == "hand-server-first" && s.origin != 0 &&
              s.applied == kFirstRunCommands - 1) {
            return true;
          }
        }
        return false;
      },
      3s))
      << "the first server's last command was never applied";
  ASSERT_EQ(first->stop(2s, SIGKILL), 128 + SIGKILL);
  first.reset();

  // The operator goes on commanding; a new server comes up.
  std::atomic<std::uint64_t> next_seq{kFirstRunCommands};
  std::jthread commander([&](std::stop_token stop) {
    while (!stop.stop_requested()) {
      write(next_seq++);
      std::this_thread::sleep_for(10ms);  // not a wait: the commands' 100 Hz
    }
  });
  Process second("teleop-hand-server",
                 args({"--config", server_cfg, "--name", "hand-server-second"}));
  const bool ok = eventually([&] { return saw("hand-server-second", HAND_OK); }, 10s);
  const auto ok_of_second = [&] {
    std::size_t n = 0;
    for (const auto& s : states()) n += s.source == "hand-server-second" && s.status == HAND_OK;
    return n;
  };
  EXPECT_TRUE(wait_until([&] { return ok_of_second() > 50; }, 5s,
                         "more than 50 OK states of the new server"));
  commander.request_stop();
  commander.join();
  EXPECT_EQ(second.stop(2s), 0) << second.stderr_text();
  EXPECT_EQ(sim.stop(2s), 0) << sim.stderr_text();
  ASSERT_TRUE(ok) << "the new server never reported OK";

  std::int64_t first_command = 0, first_applied = 0;
  std::size_t ok_states = 0;
  for (const auto& s : states()) {
    if (s.source != "hand-server-second") continue;
    if (s.status != HAND_NO_COMMAND && first_command == 0) first_command = s.t_ns;
    const bool new_command = s.origin != 0 && s.applied >= kFirstRunCommands;
    if (new_command && first_applied == 0) first_applied = s.t_ns;
    if (s.status == HAND_OK) {
      ++ok_states;
      EXPECT_GE(s.applied, kFirstRunCommands)
          << "OK, but the applied command " << s.applied << " is not one of the new server's ("
          << (s.t_ns - first_command) / kNsPerMs << " ms after its first command)";
    }
  }
  EXPECT_GT(ok_states, 50u);
  ASSERT_NE(first_command, 0);
  ASSERT_NE(first_applied, 0) << "the hand never applied a command of the new server";
  EXPECT_LE(first_applied - first_command, scaled(200ms).count() * kNsPerMs)
      << "the new server's first command was applied " << (first_applied - first_command) / kNsPerMs
      << " ms after it came";
}

}  // namespace
}  // namespace teleop::testing
