// teleop-hand-sim: the SIMULATED hand at the far end of the CAN bus (docs/can-protocol.md),
// of a hand profile (--hand sah|adapt|FILE, docs/hands.md; the SAH by default): an SAH's 13
// joints (the distal joints follow the medium ones in the hardware, so they are not
// modelled), or an ADAPT's 12 servo motors. It applies complete setpoint vectors whose
// sequence number is newer than the last (any number, for the first vector of a new host
// session: a host heartbeat with another session) and whose values lie in the joint ranges,
// moves each joint toward its setpoint through the profile's first-order lag and speed limit
// (teleop::hand::SimulatedJoints), answers each applied command with its measured joints (at
// most one state per min_state_period_ms), sends its state every state_period_ms when idle,
// and a heartbeat announcing its profile. Without host heartbeats for host_timeout_ms it
// holds where it is. No DDS: it talks CAN only, as the real hand does.
//
// Fault injection (flags), for the tests of the host's fail-safe behaviour:
//   --stop-heartbeat-after S   stop sending heartbeats S s after start
//   --drop-frames N --drop-after-commands M   ignore N setpoint frames once M commands applied
//   --bus-off-at S --bus-off-for D   (udp bus only) send a simulated bus-off error frame at
//                              S s, and "controller restarted" D s later
//   --freeze-after S           from S s on the joints stop following (the hand reports kFrozen)
//   --no-profile-announce      the 3-byte heartbeat of a hand that predates profiles

#include <algorithm>
#include <array>
#include <optional>
#include <string>

#include "teleop/app/app.hpp"
#include "teleop/can/bus_config.hpp"
#include "teleop/can/codec.hpp"
#include "teleop/config/bus_config.hpp"
#include "teleop/config/config_node.hpp"
#include "teleop/config/hand_profile.hpp"
#include "teleop/core/log.hpp"
#include "teleop/core/shutdown.hpp"
#include "teleop/core/time.hpp"
#include "teleop/hand/profile.hpp"
#include "teleop/hand/simulated_joints.hpp"

namespace teleop::hand_sim {
namespace {

struct HandSimConfig {
  hand::HandProfile profile = hand::sah_profile();  // joints, ranges, speeds, lag, CAN scale
  double range_tolerance = 0.01;    // profile units: setpoints this far beyond a range are clamped
  std::optional<double> max_speed;  // units/s, every joint; default: the profile's
  std::optional<double> time_constant_ms;  // the joints' lag, ms; default: the profile's
  double state_period_ms = 10.0;       // state frames when no command arrives, ms
  double min_state_period_ms = 0.0;    // at most one state per this, ms; 0: one per command
                                       // (2 keeps a 1 Mbit/s bus below 80 % at 1 kHz)
  double heartbeat_period_ms = 100.0;  // hand heartbeat period, ms
  double host_timeout_ms = 500.0;      // no host heartbeat for this long: hold
  can::BusConfig can;
};

struct Faults {
  std::optional<double> stop_heartbeat_after_s;
  int drop_frames = 0;
  int drop_after_commands = 0;
  std::optional<double> bus_off_at_s;
  double bus_off_for_s = 0.5;
  std::optional<double> freeze_after_s;
  bool announce_profile = true;
};

HandSimConfig load_config(const std::string& path, const hand::HandProfile& profile) {
  HandSimConfig c;
  c.profile = profile;
  if (path.empty()) return c;
  config::ConfigNode root = config::ConfigNode::load_file(path);
  if (profile.units == hand::JointUnits::kRad) {
    root.get<double>("range_tolerance_rad", c.range_tolerance, config::in_range(0.0, 0.5));
    double speed = 0.0;
    if (root.has("max_speed_rad_s")) {
      root.get<double>("max_speed_rad_s", speed, config::in_range(0.01, 100.0));
      c.max_speed = speed;
    }
  } else {
    for (const char* key : {"range_tolerance_rad", "max_speed_rad_s"}) {
      if (root.has(key)) {
        root.fail(key, "a value in rad",
                  "no rad key for hand profile '" + profile.name +
                      "' (motor units): its speed limits are in its profile (--hand FILE)");
      }
    }
  }
  if (root.has("time_constant_ms")) {
    double tau = 0.0;
    root.get<double>("time_constant_ms", tau, config::in_range(0.0, 10000.0));
    c.time_constant_ms = tau;
  }
  root.get<double>("state_period_ms", c.state_period_ms, config::in_range(1.0, 10000.0));
  root.get<double>("min_state_period_ms", c.min_state_period_ms, config::in_range(0.0, 1000.0));
  root.get<double>("heartbeat_period_ms", c.heartbeat_period_ms, config::in_range(1.0, 10000.0));
  root.get<double>("host_timeout_ms", c.host_timeout_ms, config::in_range(10.0, 60000.0));
  config::read_bus_config(root.child("can"), c.can);
  root.finish();
  return c;
}

class HandSimComponent {
 public:
  HandSimComponent(const HandSimConfig& config, const Faults& faults, int domain)
      : config_(config),
        faults_(faults),
        bus_(can::open_bus(config.can, can::BusEnd::kHand, domain)),
        assembler_(can::kCommandBaseId, config.profile.joint_count(), config.profile.can_scale),
        joints_(config.profile, config.time_constant_ms, config.max_speed) {}
  HandSimComponent(const HandSimComponent&) = delete;
  HandSimComponent& operator=(const HandSimComponent&) = delete;

  void run() {
    log::info("SIMULATED hand, profile ", config_.profile.describe(), ", lag ",
              joints_.time_constant_s() * 1e3, " ms, on ", bus_->describe(),
              faults_.announce_profile ? "" : "; heartbeats without the profile");
    start_ns_ = monotonic_ns();
    last_update_ns_ = start_ns_;
    last_host_heartbeat_ns_ = start_ns_;
    std::int64_t next_state = start_ns_;
    std::int64_t next_heartbeat = start_ns_;
    while (!shutdown_requested()) {
      if (const auto frame = bus_->receive(1)) on_frame(*frame);
      const std::int64_t now = monotonic_ns();
      if (state_pending_ && now - last_state_ns_ >= period(config_.min_state_period_ms)) {
        send_state(last_seq_);
        next_state = now + period(config_.state_period_ms);
      }
      inject_bus_faults(now);
      if (now - last_host_heartbeat_ns_ > period(config_.host_timeout_ms) && !host_lost_) {
        host_lost_ = true;  // hold where we are until the host speaks again
        integrate();
        joints_.hold();
        error_ = can::HandError::kHostHeartbeatLost;
        log::warn("no host heartbeat for ", config_.host_timeout_ms, " ms: holding");
      }
      if (now >= next_state) {
        integrate();
        send_state(last_seq_);
        next_state = now + period(config_.state_period_ms);
      }
      if (now >= next_heartbeat) {
        if (!faults_.stop_heartbeat_after_s || elapsed_s(now) < *faults_.stop_heartbeat_after_s) {
          const can::HandCondition condition = error_ == can::HandError::kFrozen
                                                   ? can::HandCondition::kFault
                                                   : can::HandCondition::kOk;
          can::Heartbeat hb{heartbeat_counter_++, static_cast<std::uint8_t>(condition),
                            static_cast<std::uint8_t>(error_)};
          if (faults_.announce_profile) {
            hb.profile_id = config_.profile.id;
            hb.joint_count = static_cast<std::uint8_t>(config_.profile.joint_count());
          }
          (void)bus_->send(can::encode_heartbeat(can::kHandHeartbeatId, hb));
        }
        next_heartbeat = now + period(config_.heartbeat_period_ms);
      }
    }
    log::info("applied ", applied_, " commands; refused ", refused_range_, " out of range and ",
              refused_stale_, " stale; ", bad_segments_, " bad segments, ", dropped_,
              " frames dropped by fault injection");
  }

 private:
  static std::int64_t period(double ms) { return static_cast<std::int64_t>(ms * 1e6); }
  double elapsed_s(std::int64_t now) const { return static_cast<double>(now - start_ns_) * 1e-9; }

  void on_frame(const can::Frame& frame) {
    const std::int64_t now = monotonic_ns();
    const bool setpoint_frame =
        !frame.is_error() && frame.id >= can::kCommandBaseId &&
        frame.id < can::kCommandBaseId + can::segment_count(config_.profile.joint_count());
    if (setpoint_frame && dropped_ < static_cast<std::uint64_t>(faults_.drop_frames) &&
        applied_ >= static_cast<std::uint64_t>(faults_.drop_after_commands)) {
      ++dropped_;
      return;
    }
    if (const auto hb = can::decode_heartbeat(can::kHostHeartbeatId, frame)) {
      last_host_heartbeat_ns_ = now;
      if (host_lost_) {
        // The host is back: no longer "lost" (the held setpoint stays until a command).
        host_lost_ = false;
        if (error_ == can::HandError::kHostHeartbeatLost) error_ = can::HandError::kNone;
      }
      // A new host (version 2) numbers its setpoints afresh: forget the last one's numbers.
      // A version-1 host says nothing of its session: keep them.
      if (hb->session != can::kNoSession && hb->session != host_session_) {
        if (host_session_ != can::kNoSession || have_applied_) {
          log::info("new host session ", hb->session, ": accepting its sequence numbers afresh");
        }
        host_session_ = hb->session;
        have_applied_ = false;
      }
      return;
    }
    const can::FeedStatus st = assembler_.feed(frame);
    if (st == can::FeedStatus::kBadLength || st == can::FeedStatus::kOutOfOrder) ++bad_segments_;
    if (st != can::FeedStatus::kComplete) return;
    if (have_applied_ && !can::seq_newer(assembler_.seq(), last_seq_)) {
      ++refused_stale_;
      error_ = can::HandError::kStaleSequence;
      return;
    }
    const auto& v = assembler_.vector();
    for (std::size_t j = 0; j < v.size(); ++j) {
      const auto& r = config_.profile.joints[j].range;
      if (v[j] < r.min - config_.range_tolerance || v[j] > r.max + config_.range_tolerance) {
        ++refused_range_;
        error_ = can::HandError::kSetpointOutOfRange;
        return;
      }
    }
    integrate();
    joints_.set_setpoint(v);  // clamped into the ranges
    last_seq_ = assembler_.seq();
    have_applied_ = true;
    host_lost_ = false;
    if (error_ != can::HandError::kFrozen) error_ = can::HandError::kNone;
    ++applied_;
    state_pending_ = true;  // sent below, as soon as min_state_period_ms allows
  }

  /// Moves every joint toward its setpoint for the time since the last update.
  void integrate() {
    const std::int64_t now = monotonic_ns();
    if (faults_.freeze_after_s && elapsed_s(now) >= *faults_.freeze_after_s) {
      error_ = can::HandError::kFrozen;
      last_update_ns_ = now;
      return;
    }
    joints_.advance(static_cast<double>(now - last_update_ns_) * 1e-9);
    last_update_ns_ = now;
  }

  void send_state(std::uint8_t seq) {
    last_state_ns_ = monotonic_ns();
    state_pending_ = false;
    if (can::encode_joints(can::kStateBaseId, seq, joints_.position().span(), frames_,
                           config_.profile.can_scale) != can::EncodeStatus::kOk) {
      return;
    }
    for (const can::Frame& f : frames_) (void)bus_->send(f);
  }

  void inject_bus_faults(std::int64_t now) {
    if (!faults_.bus_off_at_s) return;
    const double t = elapsed_s(now);
    if (!bus_off_sent_ && t >= *faults_.bus_off_at_s) {
      bus_off_sent_ = true;
      send_error(CAN_ERR_BUSOFF);
      log::warn("fault injection: simulated bus-off");
    }
    if (bus_off_sent_ && !restart_sent_ && t >= *faults_.bus_off_at_s + faults_.bus_off_for_s) {
      restart_sent_ = true;
      send_error(CAN_ERR_RESTARTED);
      log::warn("fault injection: simulated controller restart");
    }
  }

  void send_error(std::uint32_t error_class) {
    can::Frame f;
    f.error_class = error_class;
    f.dlc = 8;
    (void)bus_->send(f);
  }

  HandSimConfig config_;
  Faults faults_;
  std::unique_ptr<can::Bus> bus_;
  can::SegmentAssembler assembler_;
  hand::SimulatedJoints joints_;  // measured and setpoint, in the profile's units
  std::vector<can::Frame> frames_;
  std::int64_t start_ns_ = 0, last_update_ns_ = 0, last_state_ns_ = 0;
  std::int64_t last_host_heartbeat_ns_ = 0;
  std::uint8_t last_seq_ = 255;  // the host numbers from 0: nothing applied yet
  bool have_applied_ = false;    // false: the next complete vector is applied whatever its number
  std::uint32_t host_session_ = can::kNoSession;
  bool host_lost_ = false;
  bool state_pending_ = false;  // a command was applied and its state is not sent yet
  bool bus_off_sent_ = false, restart_sent_ = false;
  can::HandError error_ = can::HandError::kNone;
  std::uint8_t heartbeat_counter_ = 0;
  std::uint64_t applied_ = 0, refused_range_ = 0, refused_stale_ = 0, bad_segments_ = 0,
                dropped_ = 0;
};

}  // namespace
}  // namespace teleop::hand_sim

int main(int argc, char** argv) {
  using namespace teleop;
  using namespace teleop::hand_sim;
  CLI::App cli{"teleop-hand-sim: a SIMULATED hand (SAH, ADAPT, ...) at the far end of the CAN bus"};
  app::CommonOptions common;
  app::add_common_options(cli, common);
  Faults faults;
  cli.add_option("--stop-heartbeat-after", faults.stop_heartbeat_after_s,
                 "fault: stop the heartbeat S s after start")
      ->check(CLI::NonNegativeNumber);
  cli.add_option("--drop-frames", faults.drop_frames, "fault: ignore N received setpoint frames")
      ->check(CLI::NonNegativeNumber);
  cli.add_option("--drop-after-commands", faults.drop_after_commands,
                 "fault: ... once M commands were applied")
      ->check(CLI::NonNegativeNumber);
  cli.add_option("--bus-off-at", faults.bus_off_at_s,
                 "fault (udp bus): simulated bus-off S s after start")
      ->check(CLI::NonNegativeNumber);
  cli.add_option("--bus-off-for", faults.bus_off_for_s,
                 "fault: ... and controller restart D s later")
      ->check(CLI::NonNegativeNumber);
  cli.add_option("--freeze-after", faults.freeze_after_s,
                 "fault: joints stop following S s after start")
      ->check(CLI::NonNegativeNumber);
  cli.add_flag("!--no-profile-announce", faults.announce_profile,
               "send the 3-byte heartbeat of a hand that predates profiles (taken for an SAH)");
  std::string hand_profile;
  cli.add_option("--hand", hand_profile,
                 "the hand to simulate: a built-in profile (sah, the default; adapt) or a "
                 "profile file (config/hands/*.yaml, docs/hands.md)");
  return app::run(cli, argc, argv, "hand-sim", common, [&] {
    const HandSimConfig config =
        load_config(common.config, config::resolve_hand_profile(hand_profile));
    HandSimComponent sim(config, faults, common.domain);
    sim.run();
    return app::kExitOk;
  });
}
