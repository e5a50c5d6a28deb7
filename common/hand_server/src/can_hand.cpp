#include "teleop/hand/can_hand.hpp"

#include <algorithm>
#include <cstdlib>

#include "teleop/core/demand.hpp"
#include "teleop/core/format.hpp"

namespace teleop::hand {

std::string describe_announcement(const CanHand::HandAnnouncement& a) {
  if (a.profile_id == can::kNoProfile) {
    return "no profile (a hand that predates profiles, taken for an SAH: id 1, 13 joints)";
  }
  const auto name = builtin_hand_profile_name(a.profile_id);
  return "profile " + (name ? "'" + *name + "' " : std::string("")) + "(id " +
         std::to_string(a.profile_id) + ", " + std::to_string(a.joint_count) + " joints" +
         (name ? "" : "; not a built-in profile") + ")";
}

CanHand::CanHand(const HandProfile& profile, const CanHandConfig& config, can::Bus& bus,
                 std::uint32_t session)
    : profile_(profile),
      config_(config),
      bus_(bus),
      session_(session),
      state_assembler_(can::kStateBaseId, profile.joint_count(), profile.can_scale),
      measured_(profile.joint_count()) {
  TELEOP_DEMAND(session != can::kNoSession && !check_hand_profile(profile) &&
                    config.heartbeat_period_ms > 0.0,
                "CanHand: a session, a checked profile and a positive heartbeat period");
  frames_.reserve(can::kMaxSegments);
}

std::string CanHand::describe() const {
  std::string text = "the CAN hand over " + bus_.describe() + " (host session " +
                     std::to_string(session_) + ")";
  if (const auto a = hand_announcement()) text += ", which announces " + describe_announcement(*a);
  return text;
}

void CanHand::activate(std::int64_t now_ns) {
  const std::lock_guard lock(mutex_);
  start_ns_ = now_ns;
  last_hand_heartbeat_ns_ = now_ns;
}

void CanHand::cycle(std::int64_t now_ns, std::chrono::microseconds timeout,
                    hardware::HandMeasurementSink& sink) {
  const int timeout_ms = static_cast<int>((timeout.count() + 999) / 1000);
  const auto frame = bus_.receive(std::max(0, timeout_ms));
  std::optional<hardware::HandMeasurement> m;
  {
    const std::lock_guard lock(mutex_);
    if (frame) m = on_frame_locked(*frame, now_ns);
    periodic_locked(now_ns);
  }
  if (m) sink.on_measurement(*m, now_ns);  // unlocked: the sink may write()
}

std::optional<hardware::HandMeasurement> CanHand::on_frame(const can::Frame& frame,
                                                           std::int64_t now_ns) {
  const std::lock_guard lock(mutex_);
  return on_frame_locked(frame, now_ns);
}

void CanHand::periodic(std::int64_t now_ns) {
  const std::lock_guard lock(mutex_);
  periodic_locked(now_ns);
}

hardware::WriteStatus CanHand::write(std::span<const double> setpoint,
                                     const hardware::SetpointTag& tag, std::int64_t now_ns) {
  const std::lock_guard lock(mutex_);
  if (bus_off_) return hardware::WriteStatus::kBusOff;
  if (other_host_present_locked(now_ns)) return hardware::WriteStatus::kOtherHost;
  if (!hand_matches_) return hardware::WriteStatus::kNotReady;
  if (setpoint.size() != profile_.joint_count()) return hardware::WriteStatus::kFault;
  if (host_state_ == can::HostState::kIdle || host_state_ == can::HostState::kHolding) {
    host_state_ = can::HostState::kCommanding;  // a setpoint is commanding
  }
  // The hand learns of this session before it sees a setpoint of it.
  if (!heartbeat_sent_) send_heartbeat_locked(now_ns);
  const auto seq8 = static_cast<std::uint8_t>(next_seq8_++);
  // The controller saturated into the joint limits, which the profile check keeps within the
  // codec's range: a refusal here is a broken invariant, not an input error.
  const can::EncodeStatus encoded =
      can::encode_joints(can::kCommandBaseId, seq8, setpoint, frames_, profile_.can_scale);
  TELEOP_DEMAND(encoded == can::EncodeStatus::kOk, "CanHand: a saturated setpoint encodes");
  InFlight& entry = in_flight_[seq8];
  entry.tag = tag;
  entry.valid = true;
  // Not knowing the hand's current number yet, a match proves nothing either.
  entry.ambiguous = !last_reported_seq8_ || *last_reported_seq8_ == seq8;
  for (const can::Frame& f : frames_) (void)bus_.send(f);  // drops: the bus counts them
  ++counters_.setpoints_sent;
  return hardware::WriteStatus::kAccepted;
}

std::optional<hardware::HandMeasurement> CanHand::on_frame_locked(const can::Frame& frame,
                                                                  std::int64_t now_ns) {
  if (frame.is_error()) {
    if (frame.is_bus_off() && !bus_off_) {
      bus_off_ = true;
      bus_off_since_ns_ = now_ns;
    }
    if (frame.is_restarted() && bus_off_) bus_off_ = false;
    if (frame.is_error_passive()) ++counters_.error_passive;
    return std::nullopt;
  }
  if (const auto hb = can::decode_heartbeat(can::kHandHeartbeatId, frame)) {
    heard_hand_ = true;
    last_hand_heartbeat_ns_ = now_ns;
    hand_condition_ = static_cast<can::HandCondition>(hb->state);
    hand_error_ = static_cast<can::HandError>(hb->error);
    // "Host heartbeat lost" from a hand that cannot have heard this host yet is about the
    // time before it (the server started after the hand): the hand clears it at this host's
    // first heartbeat. It counts from two heartbeat periods after that one.
    hand_lost_host_before_us_ =
        hand_error_ == can::HandError::kHostHeartbeatLost &&
        (!heartbeat_sent_ || now_ns - first_heartbeat_ns_ < 2 * ns(config_.heartbeat_period_ms));
    hand_announcement_ = HandAnnouncement{hb->profile_id, hb->joint_count};
    // A hand that announces nothing predates profiles: an SAH (13 joints).
    const std::uint8_t id = hb->profile_id == can::kNoProfile ? kSahProfileId : hb->profile_id;
    const std::size_t count =
        hb->profile_id == can::kNoProfile ? kSahJointCount : std::size_t{hb->joint_count};
    hand_matches_ = id == profile_.id && count == profile_.joint_count();
    return std::nullopt;
  }
  if (const auto hb = can::decode_heartbeat(can::kHostHeartbeatId, frame)) {
    // This host's own heartbeats are not received back (SocketCAN does not loop a socket's
    // frames to itself); any other session is another host commanding the same hand.
    if (hb->session != session_) {
      other_host_session_ = hb->session;
      other_host_ns_ = now_ns;
      ++counters_.other_host_heartbeats;
    }
    return std::nullopt;
  }
  const can::FeedStatus st = state_assembler_.feed(frame);
  if (st == can::FeedStatus::kBadLength || st == can::FeedStatus::kOutOfOrder) {
    ++counters_.bad_frames;
  }
  if (st != can::FeedStatus::kComplete) return std::nullopt;
  const std::uint8_t can_seq = state_assembler_.seq();
  std::copy_n(state_assembler_.vector().begin(), measured_.size(), measured_.begin());
  last_reported_seq8_ = can_seq;
  hardware::HandMeasurement m;
  m.joints = measured_;
  const InFlight& entry = in_flight_[can_seq];
  // Not an answer to a setpoint of this session: the hand's own number from before.
  if (entry.valid && !entry.ambiguous) m.applied = entry.tag;
  return m;
}

void CanHand::controller_state(hardware::ControllerState state, std::int64_t /*now_ns*/) {
  const std::lock_guard lock(mutex_);
  switch (state) {
    case hardware::ControllerState::kIdle:
      host_state_ = can::HostState::kIdle;
      break;
    case hardware::ControllerState::kCommanding:
      host_state_ = can::HostState::kCommanding;
      break;
    case hardware::ControllerState::kHolding:
      host_state_ = can::HostState::kHolding;
      break;
    case hardware::ControllerState::kSafePose:
      host_state_ = can::HostState::kSafePose;
      break;
  }
}

void CanHand::periodic_locked(std::int64_t now_ns) {
  if (bus_off_ && config_.bus_off_recovery == BusOffRecovery::kAuto &&
      now_ns - bus_off_since_ns_ > ns(config_.bus_off_retry_ms)) {
    bus_off_ = false;
  }
  if (now_ns >= next_heartbeat_ns_) send_heartbeat_locked(now_ns);
}

void CanHand::send_heartbeat_locked(std::int64_t now_ns) {
  next_heartbeat_ns_ = now_ns + ns(config_.heartbeat_period_ms);
  if (bus_off_) return;
  (void)bus_.send(can::encode_heartbeat(
      can::kHostHeartbeatId,
      {heartbeat_counter_++, static_cast<std::uint8_t>(host_state_), 0, session_}));
  if (!heartbeat_sent_) first_heartbeat_ns_ = now_ns;
  heartbeat_sent_ = true;
}

bool CanHand::other_host_present_locked(std::int64_t now_ns) const {
  return other_host_session_ &&
         now_ns - other_host_ns_ <= ns(config_.hand_heartbeat_timeout_ms);
}

hardware::HealthReport CanHand::health(std::int64_t now_ns) const {
  const std::lock_guard lock(mutex_);
  return health_locked(now_ns);
}

hardware::HealthReport CanHand::health_locked(std::int64_t now_ns) const {
  using hardware::Health;
  if (bus_off_) return {Health::kBusOff, "CAN bus-off: nothing is sent until the controller recovers"};
  if (now_ns - last_hand_heartbeat_ns_ > ns(config_.hand_heartbeat_timeout_ms)) {
    return {Health::kFault, std::string(heard_hand_ ? "the hand's heartbeat stopped"
                                                    : "no hand heartbeat on the bus") +
                                " (timeout " + format_double(config_.hand_heartbeat_timeout_ms) +
                                " ms)"};
  }
  if (other_host_present_locked(now_ns)) {
    return {Health::kFault, "another host (session " + std::to_string(*other_host_session_) +
                                ") is on the CAN bus: sending no setpoints while its heartbeats "
                                "are seen; stop it"};
  }
  if (hand_announcement_ && !hand_matches_) {
    const auto name = builtin_hand_profile_name(hand_announcement_->profile_id);
    return {Health::kFault,
            "hand profile mismatch: this server drives hand profile " + profile_.describe() +
                " but the hand on the bus announces " + describe_announcement(*hand_announcement_) +
                ": no setpoint is sent; start the server with --hand " +
                (hand_announcement_->profile_id == can::kNoProfile ? "sah"
                 : name                                            ? *name
                                                                   : "FILE (that hand's profile)")};
  }
  if (hand_condition_ == can::HandCondition::kFault) {
    return {Health::kFault, "the hand reports a fault (error " +
                                std::to_string(static_cast<int>(hand_error_)) + ")"};
  }
  if (hand_error_ == can::HandError::kHostHeartbeatLost && !hand_lost_host_before_us_) {
    return {Health::kFault, "the hand lost this host's heartbeat: it holds"};
  }
  if (hand_error_ == can::HandError::kFrozen) {
    return {Health::kFault, "the hand reports its joints frozen"};
  }
  if (!heard_hand_) return {Health::kStarting, "waiting for the hand's heartbeat"};
  return {Health::kOk, ""};
}

bool CanHand::bus_off() const {
  const std::lock_guard lock(mutex_);
  return bus_off_;
}
std::optional<std::uint32_t> CanHand::other_host_session() const {
  const std::lock_guard lock(mutex_);
  return other_host_session_;
}
std::optional<CanHand::HandAnnouncement> CanHand::hand_announcement() const {
  const std::lock_guard lock(mutex_);
  return hand_announcement_;
}
bool CanHand::hand_matches_profile() const {
  const std::lock_guard lock(mutex_);
  return hand_matches_;
}
CanHandCounters CanHand::counters() const {
  const std::lock_guard lock(mutex_);
  return counters_;
}

}  // namespace teleop::hand

namespace teleop::hand {

std::string CanHand::summary() const {
  const CanHandCounters hw = counters();
  const can::BusCounters bus = bus_.counters();
  return std::to_string(hw.bad_frames) + " bad state frames, " + std::to_string(bus.error_frames) +
         " error frames, " + std::to_string(bus.dropped) + " frames dropped";
}

}  // namespace teleop::hand
