// The kill matrix: the whole pipeline (glove, tracker, mapper, simulated hand, hand server,
// arm server) on a domain of its own; each component in turn is SIGKILLed mid-run and
// started again, nothing else restarted. On the topics, the robot side must reach its safe
// state within twice its deadline and come back with commands applied after the restart:
//   - hand (docs/can-protocol.md): no command for command_timeout_ms (200 ms) is
//     STALE_COMMAND (then SAFE_POSE); no hand heartbeat for 500 ms is FAULT;
//   - arm (docs/arm.md): the command deadline (100 ms) missed is STALE_COMMAND.
// A dead server publishes nothing: its own side's safety (the hand holds on a lost host
// heartbeat) is not on the topics; its restart must come back, and it must not say OK before
// the hand applies its commands for longer than the hand's own command timeout.

#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "support/process.hpp"
#include "teleop/core/time.hpp"
#include "teleop/dds/participant.hpp"

namespace teleop::testing {
namespace {

using namespace std::chrono_literals;

constexpr std::int64_t kHandCommandTimeoutMs = 200;  // config/components/hand_server.yaml
constexpr std::int64_t kHandHeartbeatTimeoutMs = 500;
constexpr std::int64_t kArmDeadlineMs = 100;  // config/qos/default.xml, teleop/arm/command

struct Record {
  std::int64_t t_ns;       // CLOCK_MONOTONIC at reception
  int status;              // HandStatus or ArmStatus
  std::int64_t origin_ns;  // origin_stamp_ns of the applied command (CLOCK_REALTIME), 0: none
};

/// Every state received, per topic, with its reception time.
class StateLog {
 public:
  void add_hand(int status, std::int64_t origin) { add(hand_, status, origin); }
  void add_arm(int status, std::int64_t origin) { add(arm_, status, origin); }
  std::vector<Record> hand() {
    const std::lock_guard lock(mutex_);
    return hand_;
  }
  std::vector<Record> arm() {
    const std::lock_guard lock(mutex_);
    return arm_;
  }

 private:
  void add(std::vector<Record>& to, int status, std::int64_t origin) {
    const std::lock_guard lock(mutex_);
    to.push_back({monotonic_ns(), status, origin});
  }
  std::mutex mutex_;
  std::vector<Record> hand_, arm_;  // under mutex_
};

/// The first record at or after `after_ns` for which `pred` holds, or nullptr.
template <typename Pred>
const Record* first(const std::vector<Record>& v, std::int64_t after_ns, Pred pred) {
  for (const auto& r : v) {
    if (r.t_ns >= after_ns && pred(r)) return &r;
  }
  return nullptr;
}

bool hand_safe(const Record& r) {
  return r.status == HAND_STALE_COMMAND || r.status == HAND_SAFE_POSE || r.status == HAND_FAULT;
}

class KillMatrix : public ::testing::Test {
 protected:
  KillMatrix()
      : participant_({domain_.id(), "", "kill-matrix-test"}),
        hand_reader_(participant_, dds::kHandState,
                     [this](const HandState& s, const dds::SampleMeta&) {
                       log_.add_hand(s.status(), s.header().origin_stamp_ns());
                     }),
        arm_reader_(participant_, dds::kArmState,
                    [this](const ArmState& s, const dds::SampleMeta&) {
                      log_.add_arm(s.status(), s.header().origin_stamp_ns());
                    }) {
    // The dead-man held throughout, so that the arm tracks whenever commands flow.
    tracker_config_ = temp_path("tracker.yaml");
    std::ofstream(tracker_config_) << "synthetic: {release_every_s: 600}\n";
  }

  void start(const std::string& name) {
    std::vector<std::string> args{"--domain", domain_.str()};
    if (name == "tracker") args.insert(args.end(), {"--config", tracker_config_});
    procs_[name] = std::make_unique<Process>("teleop-" + name, args);
  }
  /// SIGKILL; returns CLOCK_MONOTONIC at the kill.
  std::int64_t kill(const std::string& name) {
    EXPECT_TRUE(procs_[name]->running()) << name << " died before its kill:\n"
                                         << procs_[name]->stderr_text();
    const std::int64_t t = monotonic_ns();
    EXPECT_EQ(procs_[name]->stop(5s, SIGKILL), 128 + SIGKILL);
    procs_.erase(name);
    return t;
  }

  /// A hand state OK whose applied command was made (origin) after `since_rt` (REALTIME).
  bool hand_fresh(std::int64_t after_mono, std::int64_t since_rt) {
    const auto h = log_.hand();
    return first(h, after_mono, [&](const Record& r) {
             return r.status == HAND_OK && r.origin_ns > since_rt;
           }) != nullptr;
  }
  bool arm_fresh(std::int64_t after_mono, std::int64_t since_rt) {
    const auto a = log_.arm();
    return first(a, after_mono, [&](const Record& r) {
             return r.status == ARM_TRACKING && r.origin_ns > since_rt;
           }) != nullptr;
  }
  /// Both robot sides following commands made from now on.
  void expect_flowing(const std::string& after, std::chrono::milliseconds within) {
    const std::int64_t mono = monotonic_ns(), rt = realtime_ns();
    EXPECT_TRUE(eventually([&] { return hand_fresh(mono, rt); }, within))
        << "hand: no OK state with a new applied command " << after;
    EXPECT_TRUE(eventually([&] { return arm_fresh(mono, rt); }, within))
        << "arm: no TRACKING state with a new applied command " << after;
  }

  /// How long after `t0` the first state of `v` for which `pred` holds arrived, in ms; -1 if
  /// none within the wait.
  template <typename Pred>
  double ms_until(bool hand, std::int64_t t0, Pred pred, std::chrono::milliseconds wait) {
    const Record* r = nullptr;
    std::vector<Record> v;
    eventually(
        [&] {
          v = hand ? log_.hand() : log_.arm();
          r = first(v, t0, pred);
          return r != nullptr;
        },
        wait);
    return r == nullptr ? -1.0 : static_cast<double>(r->t_ns - t0) * 1e-6;
  }

  /// After a restart at `restart_mono` / `restart_rt`: the hand says OK with a command made
  /// after the restart within `within`, and never says OK without one (only the states
  /// before the first fresh one can) for longer than the hand's own command timeout.
  void expect_hand_recovers(std::int64_t restart_mono, std::int64_t restart_rt,
                            std::chrono::milliseconds within) {
    ASSERT_TRUE(eventually([&] { return hand_fresh(restart_mono, restart_rt); }, within))
        << "hand: no OK state with a command applied after the restart";
    const auto h = log_.hand();
    const Record* ok = first(h, restart_mono, [](const Record& r) { return r.status == HAND_OK; });
    const Record* fresh = first(h, restart_mono, [&](const Record& r) {
      return r.status == HAND_OK && r.origin_ns > restart_rt;
    });
    ASSERT_NE(ok, nullptr);
    ASSERT_NE(fresh, nullptr);
    EXPECT_LE(static_cast<double>(fresh->t_ns - ok->t_ns) * 1e-6, kHandCommandTimeoutMs)
        << "hand: OK for " << static_cast<double>(fresh->t_ns - ok->t_ns) * 1e-6
        << " ms before any command sent after the restart was applied";
  }

  TestDomain domain_;
  dds::Participant participant_;
  StateLog log_;
  dds::Reader<HandStatePubSubType> hand_reader_;
  dds::Reader<ArmStatePubSubType> arm_reader_;
  std::string tracker_config_;
  std::map<std::string, std::unique_ptr<Process>> procs_;
};

TEST_F(KillMatrix, EachComponentKilledGoesSafeWithinTwiceItsDeadlineAndRecoversOnRestart) {
  for (const char* name : {"hand-sim", "hand-server", "arm-server", "mapper"}) start(name);
  ASSERT_TRUE(
      eventually([&] { return hand_reader_.matched() >= 1 && arm_reader_.matched() >= 1; }, 10s));
  start("glove");
  start("tracker");
  expect_flowing("at start", 15s);
  const auto twice = [](std::int64_t ms) { return static_cast<double>(2 * ms); };
  const auto restart = [&](const std::string& name) {
    std::this_thread::sleep_for(200ms);  // not a wait: the outage lasts 200 ms, in the safe state
    start(name);
  };

  {
    SCOPED_TRACE("glove");
    const std::int64_t t = kill("glove");
    const double ms = ms_until(true, t, hand_safe, 5s);
    EXPECT_GE(ms, 0.0) << "hand: never safe";
    EXPECT_LE(ms, twice(kHandCommandTimeoutMs));
    restart("glove");
    expect_flowing("after the glove's restart", 10s);
  }
  {
    SCOPED_TRACE("tracker");
    const std::int64_t t = kill("tracker");
    const auto stale = [](const Record& r) { return r.status == ARM_STALE_COMMAND; };
    const double ms = ms_until(false, t, stale, 5s);
    EXPECT_GE(ms, 0.0) << "arm: never STALE_COMMAND";
    EXPECT_LE(ms, twice(kArmDeadlineMs));
    restart("tracker");
    expect_flowing("after the tracker's restart", 10s);
  }
  {
    SCOPED_TRACE("mapper");
    const std::int64_t t = kill("mapper");
    const double hand_ms = ms_until(true, t, hand_safe, 5s);
    const double arm_ms = ms_until(
        false, t, [](const Record& r) { return r.status == ARM_STALE_COMMAND; }, 5s);
    EXPECT_GE(hand_ms, 0.0) << "hand: never safe";
    EXPECT_LE(hand_ms, twice(kHandCommandTimeoutMs));
    EXPECT_GE(arm_ms, 0.0) << "arm: never STALE_COMMAND";
    EXPECT_LE(arm_ms, twice(kArmDeadlineMs));
    restart("mapper");
    expect_flowing("after the mapper's restart", 10s);
  }
  {
    SCOPED_TRACE("hand-sim");
    const std::int64_t t = kill("hand-sim");
    const double ms = ms_until(
        true, t, [](const Record& r) { return r.status == HAND_FAULT; }, 5s);
    EXPECT_GE(ms, 0.0) << "hand: never FAULT without the hand";
    EXPECT_LE(ms, twice(kHandHeartbeatTimeoutMs));
    restart("hand-sim");
    expect_hand_recovers(monotonic_ns(), realtime_ns(), 10s);
  }
  {
    SCOPED_TRACE("hand-server");
    const std::int64_t t = kill("hand-server");
    // The server is gone: no hand state may claim anything for it (the hand holds on its own).
    std::this_thread::sleep_for(300ms);  // not a wait: 300 ms in which no hand state may come
    const auto h = log_.hand();
    EXPECT_EQ(first(h, t + 100 * kNsPerMs, [](const Record&) { return true; }), nullptr)
        << "a hand state after its server was killed";
    const std::int64_t mono = monotonic_ns(), rt = realtime_ns();
    start("hand-server");
    expect_hand_recovers(mono, rt, 10s);
  }
  {
    SCOPED_TRACE("arm-server");
    const std::int64_t t = kill("arm-server");
    std::this_thread::sleep_for(300ms);  // not a wait: 300 ms in which no arm state may come
    const auto a = log_.arm();
    EXPECT_EQ(first(a, t + 100 * kNsPerMs, [](const Record&) { return true; }), nullptr)
        << "an arm state after its server was killed";
    const std::int64_t mono = monotonic_ns(), rt = realtime_ns();
    start("arm-server");
    EXPECT_TRUE(eventually([&] { return arm_fresh(mono, rt); }, 10s))
        << "arm: no TRACKING state with a command applied after the restart";
  }
  // Everything is back: both sides follow new commands, and every component stops cleanly.
  expect_flowing("at the end", 5s);
  for (const char* name : {"glove", "tracker", "mapper", "arm-server", "hand-server", "hand-sim"}) {
    ASSERT_TRUE(procs_.count(name));
    EXPECT_EQ(procs_[name]->stop(5s), 0) << name << ":\n" << procs_[name]->stderr_text();
  }
}

}  // namespace
}  // namespace teleop::testing
