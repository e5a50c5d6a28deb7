// teleop::hand_sim::SimulatedCanHand, the hand side of the CAN protocol, on an injected clock
// and a bus that records what the hand sends: it applies newer complete setpoint vectors and
// answers each with its state, refuses stale and out-of-range ones, holds after the host's
// heartbeats stop, accepts a new host session's numbers afresh, announces its profile, and
// injects its faults at their times.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>

#include "teleop/can/codec.hpp"
#include "teleop/core/error.hpp"
#include "teleop/hand_sim/simulated_can_hand.hpp"

namespace teleop::hand_sim {
namespace {

constexpr std::int64_t kMs = 1'000'000;

/// The hand's end of a bus: what it sends is kept.
class RecordingBus : public can::Bus {
 public:
  [[nodiscard]] can::SendStatus send(const can::Frame& frame) override {
    sent.push_back(frame);
    return can::SendStatus::kSent;
  }
  [[nodiscard]] std::optional<can::Frame> receive(int) override { return std::nullopt; }
  std::string describe() const override { return "recording bus"; }
  can::BusCounters counters() const override { return {}; }
  std::size_t count(std::uint32_t id) const {
    std::size_t n = 0;
    for (const auto& f : sent) n += !f.is_error() && f.id == id;
    return n;
  }
  std::vector<can::Frame> sent;
};

/// The hand's state vectors in what it sent, decoded.
std::vector<std::vector<double>> states(const RecordingBus& bus, const hand::HandProfile& p) {
  std::vector<std::vector<double>> out;
  can::SegmentAssembler a(can::kStateBaseId, p.joint_count(), p.can_scale);
  for (const auto& f : bus.sent) {
    if (a.feed(f) == can::FeedStatus::kComplete) out.push_back(a.vector());
  }
  return out;
}

class SimulatedCanHandTest : public ::testing::Test {
 protected:
  SimulatedCanHandTest() {
    config_.profile = hand::sah_profile();
    config_.time_constant_ms = 0.0;  // joints follow at their speed limit only
    hand_.emplace(config_, faults_, bus_);
    hand_->start(now_);
    hand_->set_applied_observer(
        [this](std::uint8_t seq, std::span<const double> v, std::int64_t t) {
          applied_.push_back({seq, std::vector<double>(v.begin(), v.end()), t});
        });
  }
  void reset(const HandSimFaults& faults) {
    faults_ = faults;
    hand_.emplace(config_, faults_, bus_);
    hand_->start(now_);
  }
  void host_heartbeat(std::uint32_t session = 7) {
    can::Heartbeat hb;
    hb.session = session;
    hand_->on_frame(can::encode_heartbeat(can::kHostHeartbeatId, hb), now_);
  }
  void command(std::uint8_t seq, const std::vector<double>& v) {
    std::vector<can::Frame> frames;
    ASSERT_EQ(can::encode_joints(can::kCommandBaseId, seq, v, frames, config_.profile.can_scale),
              can::EncodeStatus::kOk);
    for (const auto& f : frames) hand_->on_frame(f, now_);
  }
  /// The clock forward by `ms` in 1 ms ticks, the host's heartbeat every 100 ms.
  void run(std::int64_t ms, bool heartbeats = true) {
    for (std::int64_t i = 0; i < ms; ++i) {
      now_ += kMs;
      if (heartbeats && now_ % (100 * kMs) == 0) host_heartbeat();
      hand_->tick(now_);
    }
  }
  /// Every flexion at `v`, the abductions (within +-15 deg) at most 0.2 rad.
  std::vector<double> all(double v) const {
    std::vector<double> out(13, v);
    for (std::size_t j : {1, 4, 7, 10}) out[j] = std::min(v, 0.2);
    return out;
  }

  struct Applied {
    std::uint8_t seq;
    std::vector<double> values;
    std::int64_t at;
  };
  HandSimConfig config_;
  HandSimFaults faults_;
  RecordingBus bus_;
  std::int64_t now_ = 1'000'000'000;
  std::optional<SimulatedCanHand> hand_;
  std::vector<Applied> applied_;
};

TEST_F(SimulatedCanHandTest, AppliesACompleteVectorAndAnswersWithItsState) {
  host_heartbeat();
  hand_->tick(now_);
  const std::size_t before = states(bus_, config_.profile).size();
  command(0, all(0.3));
  ASSERT_EQ(applied_.size(), 1u);
  EXPECT_EQ(applied_[0].seq, 0);
  EXPECT_EQ(applied_[0].at, now_);
  EXPECT_NEAR(applied_[0].values[5], 0.3, 1e-4);
  hand_->tick(now_);  // the answer goes out at the next tick
  EXPECT_EQ(states(bus_, config_.profile).size(), before + 1);
  // The joints follow at their speed limits.
  run(300);
  const auto s = states(bus_, config_.profile);
  const std::vector<double> want = all(0.3);
  for (std::size_t j = 0; j < 13; ++j) EXPECT_NEAR(s.back()[j], want[j], 1e-3) << j;
  EXPECT_EQ(hand_->counters().applied, 1u);
}

TEST_F(SimulatedCanHandTest, RefusesAStaleSequenceNumberAndAValueOutOfRange) {
  host_heartbeat();
  command(10, all(0.2));
  command(9, all(0.4));   // older
  command(10, all(0.4));  // the same
  EXPECT_EQ(hand_->counters().refused_stale, 2u);
  EXPECT_EQ(hand_->error(), can::HandError::kStaleSequence);
  std::vector<double> bad = all(0.2);
  bad[4] = 0.4;  // index_abduction: beyond 15 deg (0.26 rad) by more than the tolerance
  command(11, bad);
  EXPECT_EQ(hand_->counters().refused_range, 1u);
  EXPECT_EQ(hand_->error(), can::HandError::kSetpointOutOfRange);
  command(12, all(0.1));
  EXPECT_EQ(hand_->counters().applied, 2u);
  EXPECT_EQ(hand_->error(), can::HandError::kNone);
}

TEST_F(SimulatedCanHandTest, HoldsWhereItIsWhenTheHostsHeartbeatsStop) {
  config_.max_speed = 1.0;  // rad/s: 1.2 rad takes 1.2 s
  reset(faults_);
  host_heartbeat();
  command(0, all(1.2));
  ASSERT_EQ(hand_->counters().applied, 1u);
  run(100, false);
  EXPECT_FALSE(hand_->host_lost());
  run(450, false);  // 550 ms without a heartbeat: beyond host_timeout_ms (500)
  ASSERT_TRUE(hand_->host_lost());
  EXPECT_EQ(hand_->error(), can::HandError::kHostHeartbeatLost);
  const std::vector<double> held(hand_->position().begin(), hand_->position().end());
  EXPECT_LT(held[5], 1.2 - 0.1) << "it held on the way, not at the setpoint";
  run(200, false);
  EXPECT_EQ(std::vector<double>(hand_->position().begin(), hand_->position().end()), held);
  host_heartbeat();
  EXPECT_FALSE(hand_->host_lost());
  EXPECT_EQ(hand_->error(), can::HandError::kNone);
}

TEST_F(SimulatedCanHandTest, TakesANewHostSessionsNumbersAfresh) {
  host_heartbeat(7);
  command(200, all(0.2));
  command(3, all(0.3));  // seq_newer(3, 200) holds by wrap-around; 150 would not
  command(150, all(0.4));
  EXPECT_EQ(hand_->counters().refused_stale, 1u);
  host_heartbeat(8);       // a new host
  command(150, all(0.4));  // any number is the first of its session
  EXPECT_EQ(hand_->counters().applied, 3u);
}

TEST_F(SimulatedCanHandTest, AnnouncesItsProfileInEveryHeartbeatAndStopsThemOnRequest) {
  run(1000);
  EXPECT_EQ(bus_.count(can::kHandHeartbeatId), 10u);  // every 100 ms from start
  for (const auto& f : bus_.sent) {
    if (f.id != can::kHandHeartbeatId) continue;
    const auto hb = can::decode_heartbeat(can::kHandHeartbeatId, f);
    ASSERT_TRUE(hb.has_value());
    EXPECT_EQ(hb->profile_id, 1);
    EXPECT_EQ(hb->joint_count, 13);
  }
  bus_.sent.clear();
  HandSimFaults f;
  f.stop_heartbeat_after_s = 0.25;
  f.announce_profile = false;
  reset(f);
  run(1000);
  EXPECT_EQ(bus_.count(can::kHandHeartbeatId), 3u);  // at 0, 100 and 200 ms
  for (const auto& frame : bus_.sent) {
    if (frame.id == can::kHandHeartbeatId) {
      EXPECT_EQ(frame.dlc, 3) << "the heartbeat of a hand that predates profiles";
    }
  }
}

TEST_F(SimulatedCanHandTest, InjectsItsFaultsAtTheirTimes) {
  HandSimFaults f;
  f.drop_frames = 2;
  f.drop_after_commands = 1;
  f.freeze_after_s = 0.5;
  f.bus_off_at_s = 0.2;
  f.bus_off_for_s = 0.1;
  reset(f);
  host_heartbeat();
  command(0, all(0.1));
  command(1, all(0.2));  // 2 of its frames dropped: never complete
  EXPECT_EQ(hand_->counters().dropped, 2u);
  EXPECT_EQ(hand_->counters().applied, 1u);
  run(350);
  std::vector<std::uint32_t> errors;
  for (const auto& frame : bus_.sent) {
    if (frame.is_error()) errors.push_back(frame.error_class);
  }
  EXPECT_EQ(errors, (std::vector<std::uint32_t>{CAN_ERR_BUSOFF, CAN_ERR_RESTARTED}));
  run(200);  // past 0.5 s: frozen
  command(2, all(0.9));
  const std::vector<double> frozen(hand_->position().begin(), hand_->position().end());
  run(100);
  EXPECT_EQ(std::vector<double>(hand_->position().begin(), hand_->position().end()), frozen);
  EXPECT_EQ(hand_->error(), can::HandError::kFrozen);
}

TEST(HandSimConfig, RefusesARadKeyForAHandInMotorUnitsNamingIt) {
  const std::string path = ::testing::TempDir() + "hand_sim_motor.yaml";
  std::ofstream(path) << "max_speed_rad_s: 2\n";
  try {
    (void)load_hand_sim_config(path, hand::adapt_profile());
    FAIL() << "a rad key for a motor hand";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("max_speed_rad_s"), std::string::npos) << what;
    EXPECT_NE(what.find("motor units"), std::string::npos) << what;
  }
  std::ofstream(path) << "state_period_ms: 5\nmax_speed_rad_s: 2\n";
  const HandSimConfig c = load_hand_sim_config(path, hand::sah_profile());
  EXPECT_EQ(c.state_period_ms, 5.0);
  EXPECT_EQ(c.max_speed, 2.0);
  EXPECT_EQ(load_hand_sim_config("", hand::sah_profile()).state_period_ms, 10.0);
}

TEST(HandSimConfig, TheShippedConfigLoads) {
  const HandSimConfig c = load_hand_sim_config(
      std::string(TELEOP_SOURCE_DIR) + "/config/components/hand_sim.yaml", hand::sah_profile());
  EXPECT_GT(c.state_period_ms, 0.0);
}

}  // namespace
}  // namespace teleop::hand_sim
