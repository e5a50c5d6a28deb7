#include "teleop/hand/hand_server_core.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace teleop::hand {

const char* hand_server_status_name(HandServerStatus s) {
  switch (s) {
    case HandServerStatus::kNoCommand:
      return "NO_COMMAND";
    case HandServerStatus::kOk:
      return "OK";
    case HandServerStatus::kStaleCommand:
      return "STALE_COMMAND";
    case HandServerStatus::kSafePose:
      return "SAFE_POSE";
    case HandServerStatus::kFault:
      return "FAULT";
    case HandServerStatus::kBusOff:
      return "BUS_OFF";
    case HandServerStatus::kUnconfirmed:
      return "UNCONFIRMED";
  }
  return "UNKNOWN";
}

HandServerCore::HandServerCore(const HandServerCoreConfig& config, std::uint32_t session,
                               std::int64_t now_ns, HandServerSink& sink)
    : config_(config),
      session_(session),
      sink_(sink),
      state_assembler_(can::kStateBaseId, config.profile.joint_count(), config.profile.can_scale),
      measured_(config.profile.joint_count()),
      last_hand_heartbeat_ns_(now_ns),
      ramp_(config.profile.joint_count()),
      safe_pose_(config.profile.joint_count()),
      last_tick_ns_(now_ns),
      last_state_published_ns_(now_ns) {
  // Preconditions of the caller's validated configuration; broken ones are bugs, in every
  // build type.
  if (session == can::kNoSession || check_hand_profile(config.profile) ||
      !(config.heartbeat_period_ms > 0.0) || !(config.state_period_ms > 0.0)) {
    std::abort();
  }
  for (std::size_t j = 0; j < measured_.size(); ++j) {
    measured_[j] = config_.profile.joints[j].range.min;
    safe_pose_[j] = config_.profile.joints[j].safe;
  }
  frames_.reserve(can::kMaxSegments);
}

CommandResult HandServerCore::command(const HandCommandInput& cmd, std::int64_t now_ns) {
  const HandProfile& profile = config_.profile;
  bool finite = cmd.joints.size() == profile.joint_count();
  for (double v : cmd.joints) finite = finite && std::isfinite(v);
  if (!finite) {
    ++counters_.refused;
    return CommandResult::kRefused;
  }
  if (!profile.accepts(cmd.mode)) {
    ++counters_.refused;
    return CommandResult::kRefusedMode;
  }
  JointVector setpoint(profile.joint_count());
  for (std::size_t j = 0; j < setpoint.size(); ++j) {
    const Range& lim = profile.joints[j].range;
    setpoint[j] = std::clamp(cmd.joints[j], lim.min, lim.max);
    if (setpoint[j] != cmd.joints[j]) ++counters_.saturated;
  }
  // Commands (re)start: OK again only once the hand confirms a setpoint sent from now on.
  if (!have_command_ || now_ns - last_command_ns_ > ns(config_.command_timeout_ms)) {
    resume_index_ = setpoints_sent_;
  }
  have_command_ = true;
  last_command_ns_ = now_ns;
  last_command_seq_ = cmd.seq;
  ramping_ = false;
  if (other_host_present(now_ns)) {
    ++counters_.held_back_other_host;
    return CommandResult::kHeldBackOtherHost;
  }
  if (!hand_matches_) {
    ++counters_.held_back_hand;
    return CommandResult::kHeldBackHand;
  }
  if (!send_setpoint(setpoint, {cmd.seq, cmd.origin_stamp_ns, 0, 0, true, false}, now_ns)) {
    return CommandResult::kHeldBackBusOff;
  }
  ++counters_.commands_sent;
  return CommandResult::kSent;
}

bool HandServerCore::send_setpoint(const JointVector& setpoint, const InFlight& what,
                                   std::int64_t now_ns) {
  if (bus_off_) {
    ++counters_.held_back;
    return false;
  }
  // The hand learns of this session before it sees a setpoint of it.
  if (!heartbeat_sent_) send_heartbeat(now_ns);
  const auto seq8 = static_cast<std::uint8_t>(next_seq8_++);
  // Saturated values are within the joint limits, which the loader keeps within the codec's
  // range: a refusal here is a broken invariant, not an input error.
  if (can::encode_joints(can::kCommandBaseId, seq8, setpoint.span(), frames_,
                         config_.profile.can_scale) != can::EncodeStatus::kOk) {
    std::abort();
  }
  InFlight& entry = in_flight_[seq8];
  entry = what;
  entry.sent_ns = now_ns;
  entry.sent_index = ++setpoints_sent_;
  entry.valid = true;
  // Not knowing the hand's current number yet, a match proves nothing either.
  entry.ambiguous = !last_reported_seq8_ || *last_reported_seq8_ == seq8;
  if (!unconfirmed_since_ns_) unconfirmed_since_ns_ = now_ns;
  for (const can::Frame& f : frames_) sink_.send(f);
  return true;
}

void HandServerCore::on_frame(const can::Frame& frame, std::int64_t now_ns) {
  if (frame.is_error()) {
    if (frame.is_bus_off() && !bus_off_) {
      bus_off_ = true;
      bus_off_since_ns_ = now_ns;
    }
    if (frame.is_restarted() && bus_off_) bus_off_ = false;
    if (frame.is_error_passive()) ++counters_.error_passive;
    return;
  }
  if (const auto hb = can::decode_heartbeat(can::kHandHeartbeatId, frame)) {
    last_hand_heartbeat_ns_ = now_ns;
    hand_condition_ = static_cast<can::HandCondition>(hb->state);
    hand_error_ = static_cast<can::HandError>(hb->error);
    // "Host heartbeat lost" from a hand that cannot have heard this host yet is about the
    // time before it (the server started after the hand): the hand clears it at this core's
    // first heartbeat. It counts from two heartbeat periods after that one.
    hand_lost_host_before_us_ =
        hand_error_ == can::HandError::kHostHeartbeatLost &&
        (!heartbeat_sent_ || now_ns - first_heartbeat_ns_ < 2 * ns(config_.heartbeat_period_ms));
    hand_announcement_ = HandAnnouncement{hb->profile_id, hb->joint_count};
    // A hand that announces nothing predates profiles: an SAH (13 joints).
    const std::uint8_t id = hb->profile_id == can::kNoProfile ? kSahProfileId : hb->profile_id;
    const std::size_t count =
        hb->profile_id == can::kNoProfile ? kSahJointCount : std::size_t{hb->joint_count};
    hand_matches_ = id == config_.profile.id && count == config_.profile.joint_count();
    return;
  }
  if (const auto hb = can::decode_heartbeat(can::kHostHeartbeatId, frame)) {
    // This core's own heartbeats are not received back (SocketCAN does not loop a socket's
    // frames to itself); any other session is another host commanding the same hand.
    if (hb->session != session_) {
      other_host_session_ = hb->session;
      other_host_ns_ = now_ns;
      ++counters_.other_host_heartbeats;
    }
    return;
  }
  const can::FeedStatus st = state_assembler_.feed(frame);
  if (st == can::FeedStatus::kComplete) {
    on_state_vector(state_assembler_.seq(), now_ns);
  } else if (st == can::FeedStatus::kBadLength || st == can::FeedStatus::kOutOfOrder) {
    ++counters_.bad_frames;
  }
}

void HandServerCore::on_state_vector(std::uint8_t can_seq, std::int64_t now_ns) {
  std::copy_n(state_assembler_.vector().begin(), measured_.size(), measured_.begin());
  have_measured_ = true;
  last_reported_seq8_ = can_seq;
  const InFlight& entry = in_flight_[can_seq];
  if (!entry.valid || entry.ambiguous) {
    // Not an answer to a setpoint of this session: the hand's own number from before.
    publish({confirmed_command_seq_}, true, can_seq, now_ns);
    return;
  }
  if (entry.sent_index > confirmed_index_) {
    confirmed_index_ = entry.sent_index;
    confirmed_command_seq_ = entry.command_seq;
    // Still pending: from the first setpoint sent after this one, if any.
    if (entry.sent_index == setpoints_sent_) {
      unconfirmed_since_ns_.reset();
    } else {
      unconfirmed_since_ns_ = in_flight_[static_cast<std::uint8_t>(can_seq + 1)].sent_ns;
    }
  }
  publish(entry, true, can_seq, now_ns);
}

bool HandServerCore::other_host_present(std::int64_t now_ns) const {
  return other_host_session_ &&
         now_ns - other_host_ns_ <= ns(config_.hand_heartbeat_timeout_ms);
}

HandServerStatus HandServerCore::status(std::int64_t now_ns) const {
  if (bus_off_) return HandServerStatus::kBusOff;
  // The hand holding for want of a host heartbeat, or frozen, applies nothing of ours.
  if (now_ns - last_hand_heartbeat_ns_ > ns(config_.hand_heartbeat_timeout_ms) ||
      hand_condition_ == can::HandCondition::kFault ||
      (hand_error_ == can::HandError::kHostHeartbeatLost && !hand_lost_host_before_us_) || hand_error_ == can::HandError::kFrozen ||
      other_host_present(now_ns) || (hand_announcement_ && !hand_matches_)) {
    return HandServerStatus::kFault;
  }
  if (!have_command_) return HandServerStatus::kNoCommand;
  const std::int64_t silent = now_ns - last_command_ns_;
  if (silent > ns(config_.command_timeout_ms + config_.safe_pose_after_ms)) {
    return HandServerStatus::kSafePose;
  }
  if (silent > ns(config_.command_timeout_ms)) return HandServerStatus::kStaleCommand;
  if (confirmed_index_ <= resume_index_ ||
      (unconfirmed_since_ns_ && now_ns - *unconfirmed_since_ns_ > ns(config_.apply_timeout_ms))) {
    return HandServerStatus::kUnconfirmed;
  }
  return HandServerStatus::kOk;
}

void HandServerCore::tick(std::int64_t now_ns) {
  constexpr std::int64_t kMaxStepNs = 100 * 1'000'000;  // a late tick steps at most 0.1 s
  const double dt_s =
      static_cast<double>(std::clamp<std::int64_t>(now_ns - last_tick_ns_, 0, kMaxStepNs)) * 1e-9;
  last_tick_ns_ = now_ns;
  if (bus_off_ && config_.bus_off_recovery == BusOffRecovery::kAuto &&
      now_ns - bus_off_since_ns_ > ns(config_.bus_off_retry_ms)) {
    bus_off_ = false;
  }
  if (status(now_ns) == HandServerStatus::kSafePose) safe_pose_step(dt_s, now_ns);
  if (now_ns >= next_heartbeat_ns_) send_heartbeat(now_ns);
  if (now_ns - last_state_published_ns_ > ns(config_.state_period_ms)) {
    publish({confirmed_command_seq_}, false, 0, now_ns);  // the hand is quiet
  }
}

void HandServerCore::safe_pose_step(double dt_s, std::int64_t now_ns) {
  if (!ramping_) {
    // From where the hand is (not from the last setpoint, which it may never have applied).
    // A hand that never reported its joints is left holding: no guess is sent.
    if (!have_measured_) return;
    ramping_ = true;
    for (std::size_t j = 0; j < ramp_.size(); ++j) {
      const Range& lim = config_.profile.joints[j].range;
      ramp_[j] = std::clamp(measured_[j], lim.min, lim.max);
    }
    next_safe_resend_ns_ = now_ns;
  }
  const InFlight what{confirmed_command_seq_, 0, 0, 0, true, false};
  if (!(ramp_ == safe_pose_)) {
    // Each step stays within the joint limits: both ends are inside them.
    const double step = config_.profile.safe_pose_speed * dt_s;
    for (std::size_t j = 0; j < ramp_.size(); ++j) {
      ramp_[j] += std::clamp(safe_pose_[j] - ramp_[j], -step, step);
    }
  } else if (now_ns < next_safe_resend_ns_) {
    return;  // there: sent again every heartbeat period, for a hand that missed it
  }
  next_safe_resend_ns_ = now_ns + ns(config_.heartbeat_period_ms);
  if (other_host_present(now_ns)) {
    ++counters_.held_back_other_host;
    return;
  }
  if (!hand_matches_) {
    ++counters_.held_back_hand;
    return;
  }
  (void)send_setpoint(ramp_, what, now_ns);
}

void HandServerCore::send_heartbeat(std::int64_t now_ns) {
  next_heartbeat_ns_ = now_ns + ns(config_.heartbeat_period_ms);
  if (bus_off_) return;
  const HandServerStatus st = status(now_ns);
  const can::HostState host = st == HandServerStatus::kOk || st == HandServerStatus::kUnconfirmed
                                  ? can::HostState::kCommanding
                              : st == HandServerStatus::kStaleCommand ? can::HostState::kHolding
                              : st == HandServerStatus::kSafePose     ? can::HostState::kSafePose
                                                                      : can::HostState::kIdle;
  sink_.send(can::encode_heartbeat(
      can::kHostHeartbeatId, {heartbeat_counter_++, static_cast<std::uint8_t>(host), 0, session_}));
  if (!heartbeat_sent_) first_heartbeat_ns_ = now_ns;
  heartbeat_sent_ = true;
}

void HandServerCore::publish(const InFlight& applied, bool from_hand, std::uint8_t can_seq,
                             std::int64_t now_ns) {
  last_state_published_ns_ = now_ns;
  HandStateReport r;
  r.status = status(now_ns);
  r.applied_command_seq = applied.command_seq;
  r.origin_stamp_ns = applied.valid ? applied.origin_stamp_ns : 0;
  r.joints = measured_;
  r.from_hand = from_hand;
  r.can_seq = can_seq;
  ++counters_.states_published;
  sink_.publish(r);
}

}  // namespace teleop::hand
