// The arm path over real Fast DDS: teleop-tracker -> teleop-mapper -> teleop-arm-server for
// both arms (FR3, TX90), and the arm server's fail-safe driven by this test's own command
// writer: no motion while released, stale on a missed deadline or timeout with the joints
// decelerated to rest and held, recovery on the next valid command, garbage refused.

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <mutex>
#include <thread>
#include <vector>

#include "support/process.hpp"
#include "teleop/config/arm_config.hpp"
#include "teleop/dds/participant.hpp"

namespace teleop::testing {
namespace {

using namespace std::chrono_literals;

struct StateRecord {
  ArmStatus status;
  std::int64_t stamp_ns;
  std::vector<double> joints, joint_velocities;
  double ee[7], target[7];  // x y z qw qx qy qz
  std::uint64_t refused, joint_limit, singularity;
};

void flatten(const Pose& p, double* out) {
  out[0] = p.position().x();
  out[1] = p.position().y();
  out[2] = p.position().z();
  out[3] = p.orientation().w();
  out[4] = p.orientation().x();
  out[5] = p.orientation().y();
  out[6] = p.orientation().z();
}

double position_error_m(const StateRecord& s) {
  return std::sqrt(std::pow(s.target[0] - s.ee[0], 2) + std::pow(s.target[1] - s.ee[1], 2) +
                   std::pow(s.target[2] - s.ee[2], 2));
}

/// Every ArmState, in arrival order.
class StateLog {
 public:
  void add(const ArmState& s) {
    StateRecord r{s.status(),
                  s.header().stamp_ns(),
                  s.joints(),
                  s.joint_velocities(),
                  {},
                  {},
                  s.refused_commands(),
                  s.joint_limit_events(),
                  s.singularity_events()};
    flatten(s.ee_pose(), r.ee);
    flatten(s.target(), r.target);
    const std::lock_guard lock(mutex_);
    states_.push_back(std::move(r));
  }
  std::vector<StateRecord> snapshot() const {
    const std::lock_guard lock(mutex_);
    return states_;
  }
  std::optional<StateRecord> last() const {
    const std::lock_guard lock(mutex_);
    if (states_.empty()) return std::nullopt;
    return states_.back();
  }

 private:
  mutable std::mutex mutex_;
  std::vector<StateRecord> states_;
};

std::string arm_config(const std::string& arm) {
  return source_dir() + "/config/arm/" + arm + ".yaml";
}

class ArmPipeline : public ::testing::TestWithParam<std::string> {};

TEST_P(ArmPipeline, TrackerMapperArmServerFollowTheWristHoldOnReleaseAndReanchorWithoutAJump) {
  const config::ArmServerConfig cfg = config::load_arm_server_config(arm_config(GetParam()));
  TestDomain domain;
  dds::Participant participant({domain.id(), "", "arm-test"});
  StateLog log;
  dds::Reader<ArmStatePubSubType> reader(
      participant, dds::kArmState, [&](const ArmState& s, const dds::SampleMeta&) { log.add(s); });
  const std::vector<std::string> common{"--domain", domain.str()};
  const auto with = [&](std::vector<std::string> extra) {
    extra.insert(extra.end(), common.begin(), common.end());
    return extra;
  };
  Process server("teleop-arm-server", with({"--config", arm_config(GetParam())}));
  Process mapper("teleop-mapper", with({}));
  ASSERT_TRUE(eventually([&] { return reader.matched() >= 1; }, 10s)) << server.stderr_text();
  // The synthetic operator holds the switch 4 s, releases it 1 s, and so on: 7 s see one
  // release and one re-press.
  Process tracker("teleop-tracker", with({"--duration", "7", "--wait-readers", "1"}));
  ASSERT_EQ(tracker.wait(30s), 0) << tracker.stderr_text();
  // The tracker exits once the mapper acknowledged its samples; the arm turns stale once
  // their commands stopped coming: the whole stream went through.
  EXPECT_TRUE(wait_until([&] { return log.last() && log.last()->status == ARM_STALE_COMMAND; },
                         5s, "a stale arm state after the tracker's last sample"));
  EXPECT_EQ(mapper.stop(2s), 0) << mapper.stderr_text();
  EXPECT_EQ(server.stop(2s), 0) << server.stderr_text();

  const std::vector<StateRecord> states = log.snapshot();
  ASSERT_GT(states.size(), 300u);
  std::size_t tracking = 0, holding = 0, reanchors = 0;
  double max_error = 0.0;
  for (std::size_t i = 0; i < states.size(); ++i) {
    const StateRecord& s = states[i];
    ASSERT_EQ(s.joints.size(), static_cast<std::size_t>(cfg.arm.dof()));
    for (int j = 0; j < cfg.arm.dof(); ++j) {
      const auto& l = cfg.arm.limits[static_cast<std::size_t>(j)];
      ASSERT_GE(s.joints[j], l.q_min);
      ASSERT_LE(s.joints[j], l.q_max);
      ASSERT_LE(std::abs(s.joint_velocities[j]), l.qd_max * (1 + 1e-9));
    }
    if (s.status == ARM_TRACKING) {
      ++tracking;
      max_error = std::max(max_error, position_error_m(s));
      if (i > 0 && states[i - 1].status == ARM_HOLDING) {
        ++reanchors;
        // The press anchored on the arm's pose: the target starts where the arm stands.
        EXPECT_LT(position_error_m(s), 1e-3) << "jump at re-anchoring, state " << i;
      }
    }
    if (s.status == ARM_HOLDING) ++holding;
    // Released for longer than stop_time_s (+ slack for state timing): not one joint moves.
    if (s.status == ARM_HOLDING && i > 0 && states[i - 1].status == ARM_HOLDING) {
      std::size_t first = i;
      while (first > 0 && states[first - 1].status == ARM_HOLDING) --first;
      if (s.stamp_ns - states[first].stamp_ns >
          static_cast<std::int64_t>((cfg.stop_time_s + 0.1) * 1e9)) {
        EXPECT_EQ(s.joints, states[i - 1].joints) << "moved while released, state " << i;
      }
    }
  }
  EXPECT_GT(tracking, 100u);
  EXPECT_GT(holding, 20u);
  EXPECT_GE(reanchors, 1u);
  EXPECT_LT(max_error, 0.02) << "tracking error, m";
  EXPECT_EQ(states.back().joint_limit, 0u);
  EXPECT_EQ(states.back().singularity, 0u);
  EXPECT_EQ(states.back().refused, 0u);
}

INSTANTIATE_TEST_SUITE_P(Arms, ArmPipeline, ::testing::Values("fr3", "tx90"));

/// The arm server alone, commanded by this test.
class ArmFailSafe : public ::testing::Test {
 protected:
  /// Starts the server on config/arm/fr3.yaml with the line starting `key:` replaced by
  /// `line` (when given).
  void start(const std::string& key = "", const std::string& line = "") {
    config_path_ = temp_path("arm.yaml");
    {
      std::ifstream in(arm_config("fr3"));
      std::ofstream out(config_path_);
      std::string text;
      bool replaced = key.empty();
      while (std::getline(in, text)) {
        if (!key.empty() && text.rfind(key + ":", 0) == 0) {
          text = line;
          replaced = true;
        }
        out << text << "\n";
      }
      ASSERT_TRUE(replaced) << key;
    }
    cfg_ = config::load_arm_server_config(config_path_);
    participant_.emplace(dds::ParticipantOptions{domain_.id(), "", "arm-failsafe-test"});
    reader_.emplace(*participant_, dds::kArmState,
                    [this](const ArmState& s, const dds::SampleMeta&) { log_.add(s); });
    writer_.emplace(*participant_, dds::kArmCommand);
    server_.emplace("teleop-arm-server",
                    std::vector<std::string>{"--domain", domain_.str(), "--config", config_path_});
    ASSERT_TRUE(eventually([&] { return reader_->matched() >= 1 && writer_->matched() >= 1; }, 10s))
        << server_->stderr_text();
    ASSERT_TRUE(eventually([&] { return log_.last().has_value(); }, 5s));
    home_ = *log_.last();
  }
  void TearDown() override {
    if (server_) {
      // Generous: on a loaded machine Fast DDS's participant teardown alone took over 2 s.
      EXPECT_EQ(server_->stop(scaled(5s)), 0) << server_->stderr_text();
    }
  }
  /// Sends `n` commands at 100 Hz: home's pose moved by `offset`.
  void send(int n, bool engaged, double dx, double dy, double dz,
            double nan_at = std::numeric_limits<double>::quiet_NaN(), bool poison = false) {
    for (int i = 0; i < n; ++i) {
      ArmCommand c;
      c.header().seq(seq_++);
      c.header().stamp_ns(1);
      c.header().origin_stamp_ns(1);
      c.header().source("arm-failsafe-test");
      c.target().position().x(poison ? nan_at : home_.ee[0] + dx);
      c.target().position().y(home_.ee[1] + dy);
      c.target().position().z(home_.ee[2] + dz);
      c.target().orientation().w(home_.ee[3]);
      c.target().orientation().x(home_.ee[4]);
      c.target().orientation().y(home_.ee[5]);
      c.target().orientation().z(home_.ee[6]);
      c.engaged(engaged);
      ASSERT_TRUE(writer_->write(c));
      std::this_thread::sleep_for(10ms);  // not a wait: the commands' 100 Hz
    }
  }
  bool status_becomes(ArmStatus s, std::chrono::milliseconds t) {
    return eventually([&] { return log_.last() && log_.last()->status == s; }, t);
  }
  /// Waits until the joints have been at rest (zero velocity) for a while and returns them.
  std::vector<double> wait_at_rest() {
    EXPECT_TRUE(eventually(
        [&] {
          const auto l = log_.last();
          if (!l) return false;
          for (double v : l->joint_velocities) {
            if (v != 0.0) return false;
          }
          return true;
        },
        5s));
    return log_.last()->joints;
  }

  TestDomain domain_;
  std::string config_path_;
  config::ArmServerConfig cfg_;
  StateLog log_;
  StateRecord home_{};
  std::uint64_t seq_ = 0;
  std::optional<dds::Participant> participant_;
  std::optional<dds::Reader<ArmStatePubSubType>> reader_;
  std::optional<dds::Writer<ArmCommandPubSubType>> writer_;
  std::optional<Process> server_;
};

TEST_F(ArmFailSafe, NeverMovesWhileReleased) {
  start();
  send(100, false, 0.0, 0.2, -0.1);  // 1 s of released commands toward a far target
  const auto l = log_.last();
  ASSERT_TRUE(l);
  EXPECT_EQ(l->status, ARM_HOLDING);
  EXPECT_EQ(l->joints, home_.joints);
}

TEST_F(ArmFailSafe, AMissedDeadlineStopsTheArmAndTheNextCommandResumes) {
  // A timeout far longer than the test: only the DDS deadline (100 ms in the default reader
  // profile) can make the arm stale here.
  start("command_timeout_ms", "command_timeout_ms: 60000.0");
  send(40, true, 0.0, 0.25, 0.0);  // moving when the commands stop
  ASSERT_TRUE(status_becomes(ARM_STALE_COMMAND, 3s)) << server_->stderr_text();
  const std::vector<double> held = wait_at_rest();
  std::this_thread::sleep_for(300ms);  // not a wait: 300 ms more of silence, the arm held
  EXPECT_EQ(log_.last()->joints, held);
  EXPECT_EQ(log_.last()->status, ARM_STALE_COMMAND);
  // No restart: the next valid command is followed.
  send(30, true, 0.0, 0.25, 0.0);
  EXPECT_EQ(log_.last()->status, ARM_TRACKING);
  EXPECT_NE(log_.last()->joints, held);
}

TEST_F(ArmFailSafe, ATimeoutStopsTheArmWithinStopTime) {
  start();
  send(40, true, 0.0, -0.25, 0.0);
  ASSERT_TRUE(status_becomes(ARM_STALE_COMMAND, 3s));
  // The first stale state's velocities, then rest no later than stop_time_s after it
  // (generously: states go out at 100 Hz, and the machine is shared).
  const std::vector<StateRecord> states = log_.snapshot();
  std::size_t first_stale = 0;
  while (first_stale < states.size() && states[first_stale].status != ARM_STALE_COMMAND)
    ++first_stale;
  ASSERT_LT(first_stale, states.size());
  (void)wait_at_rest();
  const std::vector<StateRecord> later = log_.snapshot();
  std::int64_t rest_ns = 0;
  for (std::size_t i = first_stale; i < later.size(); ++i) {
    bool zero = true;
    for (double v : later[i].joint_velocities) zero = zero && v == 0.0;
    if (zero) {
      rest_ns = later[i].stamp_ns - later[first_stale].stamp_ns;
      break;
    }
  }
  EXPECT_LT(rest_ns, static_cast<std::int64_t>((cfg_.stop_time_s + 0.5) * 1e9));
}

TEST_F(ArmFailSafe, RefusesNonFiniteAndOutOfWorkspaceTargetsAndHolds) {
  start();
  send(20, true, 0.0, 0.0, 0.0);  // engaged on the pose it stands in
  send(50, true, 0.0, 0.0, 0.0, std::numeric_limits<double>::quiet_NaN(), true);
  send(50, true, 0.0, 0.0, 5.0);  // far above the workspace box
  ASSERT_TRUE(eventually([&] { return log_.last()->refused >= 100; }, 3s));
  // Garbage does not keep the arm alive: it is stale, at rest, where it was.
  ASSERT_TRUE(status_becomes(ARM_STALE_COMMAND, 3s));
  const std::vector<double> held = wait_at_rest();
  for (std::size_t j = 0; j < held.size(); ++j) EXPECT_NEAR(held[j], home_.joints[j], 1e-3);
  EXPECT_LT(std::abs(log_.last()->target[2] - home_.ee[2]), 1e-6);  // never the refused target
}

TEST(ArmLinkGuard, AMapperThatLeavesStopsTheArmAndTheNextValidCommandResumesIt) {
  // Deadlines of an hour in this profile (a QoS file must set one, docs/qos.md) and a timeout
  // far longer than the test: only the DDS view of the command writer (its match, here; its
  // liveliness) can make the arm stale when the mapper goes.
  const std::string qos = temp_path("no_deadline.xml");
  {
    std::ifstream in(source_dir() + "/config/qos/default.xml");
    std::ofstream out(qos);
    for (std::string line; std::getline(in, line);) {
      out << (line.find("<deadline>") == std::string::npos
                  ? line
                  : "        <deadline><period><sec>3600</sec></period></deadline>")
          << "\n";
    }
  }
  const std::string arm_yaml = temp_path("arm.yaml");
  {
    std::ifstream in(arm_config("fr3"));
    std::ofstream out(arm_yaml);
    for (std::string line; std::getline(in, line);) {
      out << (line.rfind("command_timeout_ms:", 0) == 0 ? "command_timeout_ms: 60000.0" : line)
          << "\n";
    }
  }
  TestDomain domain;
  dds::Participant participant({domain.id(), qos, "arm-liveliness-test"});
  StateLog log;
  dds::Reader<ArmStatePubSubType> reader(
      participant, dds::kArmState, [&](const ArmState& s, const dds::SampleMeta&) { log.add(s); });
  const std::vector<std::string> common{"--domain", domain.str(), "--qos", qos};
  const auto with = [&](std::vector<std::string> extra) {
    extra.insert(extra.end(), common.begin(), common.end());
    return extra;
  };
  const auto status_becomes = [&](ArmStatus s, std::chrono::milliseconds t) {
    return eventually([&] { return log.last() && log.last()->status == s; }, t);
  };
  Process server("teleop-arm-server", with({"--config", arm_yaml}));
  Process mapper("teleop-mapper", with({}));
  Process tracker("teleop-tracker", with({"--duration", "40"}));
  ASSERT_TRUE(status_becomes(ARM_TRACKING, 15s)) << server.stderr_text();
  // A clean exit deletes the writer: the server's reader is unmatched at once. (A killed
  // mapper is noticed only when Fast DDS drops its participant; docs/arm.md says what was
  // measured, and the deadline and timeout guards are the fast ones.)
  EXPECT_EQ(mapper.stop(2s), 0) << mapper.stderr_text();
  ASSERT_TRUE(status_becomes(ARM_STALE_COMMAND, 5s)) << server.stderr_text();
  EXPECT_NE(server.stderr_text().find("no command writer left"), std::string::npos)
      << server.stderr_text();
  // The next valid command is followed: nothing restarted. (This test's own writer, so that
  // no new participant's discovery is timed here.)
  dds::Writer<ArmCommandPubSubType> writer(participant, dds::kArmCommand);
  ASSERT_TRUE(eventually([&] { return writer.matched() >= 1; }, 10s));
  const StateRecord now = *log.last();
  ASSERT_TRUE(eventually(
      [&] {
        ArmCommand c;
        c.header().source("arm-liveliness-test");
        c.target().position().x(now.ee[0]);
        c.target().position().y(now.ee[1]);
        c.target().position().z(now.ee[2]);
        c.target().orientation().w(now.ee[3]);
        c.target().orientation().x(now.ee[4]);
        c.target().orientation().y(now.ee[5]);
        c.target().orientation().z(now.ee[6]);
        c.engaged(true);
        (void)writer.write(c);
        return log.last()->status == ARM_TRACKING;
      },
      10s))
      << server.stderr_text();
  EXPECT_EQ(tracker.stop(2s), 0) << tracker.stderr_text();
  EXPECT_EQ(server.stop(2s), 0) << server.stderr_text();
}

TEST(TrackerReplay, PublishesTheFileWithItsDeadmanStatesInOrder) {
  const std::string csv = temp_path("wrist.csv");
  {
    std::ofstream out(csv);
    out << "stamp_ns,x,y,z,qw,qx,qy,qz,deadman\n";
    for (int i = 0; i < 50; ++i) {  // 1 s at 50 Hz, released for the last 20
      out << 1'000'000'000LL + i * 20'000'000LL << "," << 0.001 * i << ",0.0,1.0,1,0,0,0,"
          << (i < 30 ? 1 : 0) << "\n";
    }
  }
  TestDomain domain;
  dds::Participant participant({domain.id(), "", "replay-test"});
  std::mutex mutex;
  std::vector<std::pair<double, bool>> got;
  dds::Reader<WristPosePubSubType> reader(participant, dds::kWrist,
                                          [&](const WristPose& s, const dds::SampleMeta&) {
                                            const std::lock_guard lock(mutex);
                                            got.emplace_back(s.pose().position().x(), s.deadman());
                                          });
  Process tracker("teleop-tracker",
                  {"--domain", domain.str(), "--replay", csv, "--wait-readers", "1"});
  ASSERT_EQ(tracker.wait(20s), 0) << tracker.stderr_text();
  // The replay exits once this reader acknowledged its samples: the file's last row is here.
  ASSERT_TRUE(wait_until(
      [&] {
        const std::lock_guard lock(mutex);
        return !got.empty() && std::lround(got.back().first / 0.001) == 49;
      },
      2s, "the replay's last row (x 0.049)"));
  const std::lock_guard lock(mutex);
  // The writer may match this reader a moment before this reader matches it: the first
  // sample or two can go before discovery completes. The rest arrive, in order, intact.
  ASSERT_GE(got.size(), 45u);
  const auto first = static_cast<int>(std::lround(got.front().first / 0.001));
  ASSERT_EQ(got.size(), static_cast<std::size_t>(50 - first));
  for (std::size_t k = 0; k < got.size(); ++k) {
    const int i = first + static_cast<int>(k);
    EXPECT_DOUBLE_EQ(got[k].first, 0.001 * i);
    EXPECT_EQ(got[k].second, i < 30) << i;
  }
}

TEST(TrackerReplay, RefusesAMalformedFileNamingTheLine) {
  const std::string csv = temp_path("bad.csv");
  {
    std::ofstream out(csv);
    out << "stamp_ns,x,y,z,qw,qx,qy,qz,deadman\n1,0,0,0,1,0,0,0,1\n2,0,0,0,1,0,0,0,maybe\n";
  }
  Process tracker("teleop-tracker", {"--replay", csv});
  ASSERT_EQ(tracker.wait(10s), 1);
  EXPECT_NE(tracker.stderr_text().find(csv + ":3: column 'deadman': got 'maybe', expected 0 or 1"),
            std::string::npos)
      << tracker.stderr_text();
}

}  // namespace
}  // namespace teleop::testing
