#include "teleop/hand_sim/simulated_can_hand.hpp"

#include <utility>

#include "teleop/config/bus_config.hpp"
#include "teleop/config/config_node.hpp"
#include "teleop/core/log.hpp"

namespace teleop::hand_sim {

HandSimConfig load_hand_sim_config(const std::string& path, const hand::HandProfile& profile) {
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

SimulatedCanHand::SimulatedCanHand(HandSimConfig config, HandSimFaults faults, can::Bus& bus)
    : config_(std::move(config)),
      faults_(faults),
      bus_(bus),
      assembler_(can::kCommandBaseId, config_.profile.joint_count(), config_.profile.can_scale),
      joints_(config_.profile, config_.time_constant_ms, config_.max_speed) {}

void SimulatedCanHand::start(std::int64_t now_ns) {
  start_ns_ = now_ns;
  last_update_ns_ = now_ns;
  last_host_heartbeat_ns_ = now_ns;
  next_state_ns_ = now_ns;
  next_heartbeat_ns_ = now_ns;
}

void SimulatedCanHand::tick(std::int64_t now) {
  if (state_pending_ && now - last_state_ns_ >= period(config_.min_state_period_ms)) {
    send_state(last_seq_, now);
    next_state_ns_ = now + period(config_.state_period_ms);
  }
  inject_bus_faults(now);
  if (now - last_host_heartbeat_ns_ > period(config_.host_timeout_ms) && !host_lost_) {
    host_lost_ = true;  // hold where we are until the host speaks again
    integrate(now);
    joints_.hold();
    error_ = can::HandError::kHostHeartbeatLost;
    log::warn("no host heartbeat for ", config_.host_timeout_ms, " ms: holding");
  }
  if (now >= next_state_ns_) {
    integrate(now);
    send_state(last_seq_, now);
    next_state_ns_ = now + period(config_.state_period_ms);
  }
  if (now >= next_heartbeat_ns_) {
    if (!faults_.stop_heartbeat_after_s || elapsed_s(now) < *faults_.stop_heartbeat_after_s) {
      const can::HandCondition condition =
          error_ == can::HandError::kFrozen ? can::HandCondition::kFault : can::HandCondition::kOk;
      can::Heartbeat hb{heartbeat_counter_++, static_cast<std::uint8_t>(condition),
                        static_cast<std::uint8_t>(error_)};
      if (faults_.announce_profile) {
        hb.profile_id = config_.profile.id;
        hb.joint_count = static_cast<std::uint8_t>(config_.profile.joint_count());
      }
      (void)bus_.send(can::encode_heartbeat(can::kHandHeartbeatId, hb));
    }
    next_heartbeat_ns_ = now + period(config_.heartbeat_period_ms);
  }
}

void SimulatedCanHand::on_frame(const can::Frame& frame, std::int64_t now) {
  const bool setpoint_frame =
      !frame.is_error() && frame.id >= can::kCommandBaseId &&
      frame.id < can::kCommandBaseId + can::segment_count(config_.profile.joint_count());
  if (setpoint_frame && counters_.dropped < static_cast<std::uint64_t>(faults_.drop_frames) &&
      counters_.applied >= static_cast<std::uint64_t>(faults_.drop_after_commands)) {
    ++counters_.dropped;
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
  if (st == can::FeedStatus::kBadLength || st == can::FeedStatus::kOutOfOrder) {
    ++counters_.bad_segments;
  }
  if (st != can::FeedStatus::kComplete) return;
  if (have_applied_ && !can::seq_newer(assembler_.seq(), last_seq_)) {
    ++counters_.refused_stale;
    error_ = can::HandError::kStaleSequence;
    return;
  }
  const auto& v = assembler_.vector();
  for (std::size_t j = 0; j < v.size(); ++j) {
    const auto& r = config_.profile.joints[j].range;
    if (v[j] < r.min - config_.range_tolerance || v[j] > r.max + config_.range_tolerance) {
      ++counters_.refused_range;
      error_ = can::HandError::kSetpointOutOfRange;
      return;
    }
  }
  integrate(now);
  joints_.set_setpoint(v);  // clamped into the ranges
  last_seq_ = assembler_.seq();
  have_applied_ = true;
  host_lost_ = false;
  if (error_ != can::HandError::kFrozen) error_ = can::HandError::kNone;
  ++counters_.applied;
  state_pending_ = true;  // sent at the next tick, as soon as min_state_period_ms allows
  if (observer_) observer_(last_seq_, std::span<const double>(v.data(), v.size()), now);
}

void SimulatedCanHand::integrate(std::int64_t now) {
  if (faults_.freeze_after_s && elapsed_s(now) >= *faults_.freeze_after_s) {
    error_ = can::HandError::kFrozen;
    last_update_ns_ = now;
    return;
  }
  joints_.advance(static_cast<double>(now - last_update_ns_) * 1e-9);
  last_update_ns_ = now;
}

void SimulatedCanHand::send_state(std::uint8_t seq, std::int64_t now) {
  last_state_ns_ = now;
  state_pending_ = false;
  if (can::encode_joints(can::kStateBaseId, seq, joints_.position().span(), frames_,
                         config_.profile.can_scale) != can::EncodeStatus::kOk) {
    return;
  }
  for (const can::Frame& f : frames_) (void)bus_.send(f);
  ++counters_.states_sent;
}

void SimulatedCanHand::inject_bus_faults(std::int64_t now) {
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

void SimulatedCanHand::send_error(std::uint32_t error_class) {
  can::Frame f;
  f.error_class = error_class;
  f.dlc = 8;
  (void)bus_.send(f);
}

}  // namespace teleop::hand_sim
