#include "teleop/hand/hand_controller.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "teleop/core/demand.hpp"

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

HandController::HandController(const HandControllerConfig& config,
                               hardware::HandHardware& hardware, std::int64_t now_ns,
                               HandStateSink& sink)
    : config_(config),
      hardware_(hardware),
      sink_(sink),
      measured_(config.profile.joint_count()),
      ramp_(config.profile.joint_count()),
      safe_pose_(config.profile.joint_count()),
      last_sent_(config.profile.joint_count()),
      tokens_(rate_burst(config.profile.max_command_rate_hz)),
      tokens_ns_(now_ns),
      pending_setpoint_(config.profile.joint_count()),
      last_tick_ns_(now_ns),
      last_state_published_ns_(now_ns) {
  // Preconditions of the caller's validated configuration; broken ones are bugs, in every
  // build type.
  TELEOP_DEMAND(!check_hand_profile(config.profile) && config.state_period_ms > 0.0 &&
                    config.safe_pose_resend_ms > 0.0 && config.speed_limit_max_interval_ms > 0.0,
                "HandController: a checked profile and positive periods");
  for (std::size_t j = 0; j < measured_.size(); ++j) {
    measured_[j] = config_.profile.joints[j].range.min;
    safe_pose_[j] = config_.profile.joints[j].safe;
  }
}

CommandResult HandController::command(const HandCommandInput& cmd, std::int64_t now_ns) {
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
  // Commands (re)start: OK again only once the hand confirms a setpoint written from now on.
  if (!have_command_ || now_ns - last_command_ns_ > ns(config_.command_timeout_ms)) {
    resume_index_ = setpoints_sent_;
  }
  have_command_ = true;
  last_command_ns_ = now_ns;
  ramping_ = false;
  if (pending_) ++counters_.rate_dropped;  // replaced before the rate let it out
  pending_ = true;
  pending_setpoint_ = setpoint;
  pending_seq_ = cmd.seq;
  pending_origin_ns_ = cmd.origin_stamp_ns;
  return send_pending(now_ns);
}

CommandResult HandController::send_pending(std::int64_t now_ns) {
  refill_tokens(now_ns);
  if (tokens_ < 1.0) return CommandResult::kDeferredRate;
  pending_ = false;
  const CommandResult r = write(pending_setpoint_, pending_seq_, pending_origin_ns_, now_ns);
  if (r == CommandResult::kSent) ++counters_.commands_sent;
  return r;
}

CommandResult HandController::write(JointVector setpoint, std::uint64_t command_seq,
                                    std::int64_t origin_ns, std::int64_t now_ns) {
  // The hardware's own word first: a faulty or unready hand is written nothing.
  switch (hardware_.health(now_ns).health) {
    case hardware::Health::kBusOff:
      ++counters_.held_back;
      return CommandResult::kHeldBackBusOff;
    case hardware::Health::kFault:
      ++counters_.held_back_fault;
      return CommandResult::kHeldBackFault;
    case hardware::Health::kStarting:
      ++counters_.held_back_hand;
      return CommandResult::kHeldBackHand;
    case hardware::Health::kOk:
      break;
  }
  if (reference_from_measured_ && !have_measured_) {
    // Where the hand is is not known: a first setpoint could be a jump. Hands report their
    // joints when idle (docs/can-protocol.md), so this lasts about one state period.
    ++counters_.held_back_no_state;
    return CommandResult::kHeldBackNoState;
  }
  limit_speed(setpoint, now_ns);
  const hardware::SetpointTag tag{command_seq, origin_ns, setpoints_sent_ + 1};
  switch (hardware_.write(setpoint.span(), tag, now_ns)) {
    case hardware::WriteStatus::kAccepted:
      break;
    case hardware::WriteStatus::kBusOff:
      ++counters_.held_back;
      return CommandResult::kHeldBackBusOff;
    case hardware::WriteStatus::kFault:
      ++counters_.held_back_fault;
      return CommandResult::kHeldBackFault;
    case hardware::WriteStatus::kOtherHost:
      ++counters_.held_back_other_host;
      return CommandResult::kHeldBackOtherHost;
    case hardware::WriteStatus::kNotReady:
      ++counters_.held_back_hand;
      return CommandResult::kHeldBackHand;
  }
  setpoints_sent_ = tag.index;
  sent_ns_[tag.index % sent_ns_.size()] = now_ns;
  if (!unconfirmed_since_ns_) unconfirmed_since_ns_ = now_ns;
  last_sent_ = setpoint;
  last_sent_ns_ = now_ns;
  reference_from_measured_ = false;
  tokens_ -= 1.0;
  return CommandResult::kSent;
}

void HandController::refill_tokens(std::int64_t now_ns) {
  const double elapsed_s =
      static_cast<double>(std::max<std::int64_t>(now_ns - tokens_ns_, 0)) * 1e-9;
  tokens_ = std::min(rate_burst(config_.profile.max_command_rate_hz),
                     tokens_ + elapsed_s * config_.profile.max_command_rate_hz);
  tokens_ns_ = now_ns;
}

void HandController::limit_speed(JointVector& setpoint, std::int64_t now_ns) {
  const double max_dt_s = config_.speed_limit_max_interval_ms * 1e-3;
  const double dt_s =
      reference_from_measured_
          ? max_dt_s
          : std::clamp(static_cast<double>(now_ns - last_sent_ns_) * 1e-9, 0.0, max_dt_s);
  for (std::size_t j = 0; j < setpoint.size(); ++j) {
    const JointProfile& jp = config_.profile.joints[j];
    // The measured joints may lie outside the limits; the reference is kept inside them, so
    // the limited setpoint is too (both ends are).
    const double from = reference_from_measured_
                            ? std::clamp(measured_[j], jp.range.min, jp.range.max)
                            : last_sent_[j];
    const double step = jp.max_speed * dt_s;
    const double limited = std::clamp(setpoint[j], from - step, from + step);
    if (limited != setpoint[j]) ++counters_.speed_limited;
    setpoint[j] = limited;
  }
}

void HandController::poll(std::int64_t now_ns) {
  if (pending_) (void)send_pending(now_ns);
}

std::optional<std::int64_t> HandController::next_poll_ns() const {
  if (!pending_) return std::nullopt;
  const double wait_s = std::max(0.0, 1.0 - tokens_) / config_.profile.max_command_rate_hz;
  return tokens_ns_ + static_cast<std::int64_t>(std::ceil(wait_s * 1e9));
}

void HandController::on_measurement(const hardware::HandMeasurement& m, std::int64_t now_ns) {
  if (m.joints.size() == measured_.size()) {
    bool finite = true;
    for (double v : m.joints) finite = finite && std::isfinite(v);
    if (finite) {
      measured_ = m.joints;
      have_measured_ = true;
    }
  }
  if (!m.applied || m.applied->index == 0 || m.applied->index > setpoints_sent_) {
    // Not an answer to a setpoint of this controller.
    publish(confirmed_command_seq_, 0, true, 0, now_ns);
    return;
  }
  const hardware::SetpointTag& tag = *m.applied;
  if (tag.index > confirmed_index_) {
    confirmed_index_ = tag.index;
    confirmed_command_seq_ = tag.command_seq;
    // Still pending: from the first setpoint written after this one, if any.
    if (tag.index == setpoints_sent_) {
      unconfirmed_since_ns_.reset();
    } else {
      unconfirmed_since_ns_ = sent_ns_[(tag.index + 1) % sent_ns_.size()];
    }
  }
  publish(tag.command_seq, tag.origin_stamp_ns, true, tag.index, now_ns);
}

HandServerStatus HandController::status(std::int64_t now_ns) const {
  switch (hardware_.health(now_ns).health) {
    case hardware::Health::kBusOff:
      return HandServerStatus::kBusOff;
    case hardware::Health::kFault:
      return HandServerStatus::kFault;
    case hardware::Health::kStarting:
    case hardware::Health::kOk:
      break;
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

void HandController::tick(std::int64_t now_ns) {
  constexpr std::int64_t kMaxStepNs = 100 * 1'000'000;  // a late tick steps at most 0.1 s
  const double dt_s =
      static_cast<double>(std::clamp<std::int64_t>(now_ns - last_tick_ns_, 0, kMaxStepNs)) * 1e-9;
  last_tick_ns_ = now_ns;
  const HandServerStatus st = status(now_ns);
  // After a fault the hand may be anywhere: the next setpoint steps from what it reports.
  if (st == HandServerStatus::kFault || st == HandServerStatus::kBusOff) {
    reference_from_measured_ = true;
    pending_ = false;
  }
  hardware_.controller_state(
      st == HandServerStatus::kOk || st == HandServerStatus::kUnconfirmed
          ? hardware::ControllerState::kCommanding
      : st == HandServerStatus::kStaleCommand ? hardware::ControllerState::kHolding
      : st == HandServerStatus::kSafePose     ? hardware::ControllerState::kSafePose
                                              : hardware::ControllerState::kIdle,
      now_ns);
  poll(now_ns);
  if (st == HandServerStatus::kSafePose) safe_pose_step(dt_s, now_ns);
  // A state at least every state period while the hand is quiet, and at once when the
  // status changes (a fault starts with no setpoint out, so no measurement may announce it).
  if (now_ns - last_state_published_ns_ > ns(config_.state_period_ms) ||
      status(now_ns) != last_published_status_) {
    publish(confirmed_command_seq_, 0, false, 0, now_ns);
  }
}

void HandController::safe_pose_step(double dt_s, std::int64_t now_ns) {
  if (!ramping_) {
    // From where the hand is (not from the last setpoint, which it may never have applied).
    // A hand that never reported its joints is left holding: no guess is written.
    if (!have_measured_) return;
    ramping_ = true;
    for (std::size_t j = 0; j < ramp_.size(); ++j) {
      const Range& lim = config_.profile.joints[j].range;
      ramp_[j] = std::clamp(measured_[j], lim.min, lim.max);
    }
    next_safe_resend_ns_ = now_ns;
  }
  if (!(ramp_ == safe_pose_)) {
    // Each step stays within the joint limits: both ends are inside them.
    const double step = config_.profile.safe_pose_speed * dt_s;
    for (std::size_t j = 0; j < ramp_.size(); ++j) {
      ramp_[j] += std::clamp(safe_pose_[j] - ramp_[j], -step, step);
    }
  } else if (now_ns < next_safe_resend_ns_) {
    return;  // there: written again every resend period, for a hand that missed it
  }
  next_safe_resend_ns_ = now_ns + ns(config_.safe_pose_resend_ms);
  refill_tokens(now_ns);
  if (tokens_ < 1.0) return;  // the next tick writes it
  (void)write(ramp_, confirmed_command_seq_, 0, now_ns);
}

void HandController::publish(std::uint64_t command_seq, std::int64_t origin_ns, bool from_hand,
                             std::uint64_t index, std::int64_t now_ns) {
  last_state_published_ns_ = now_ns;
  HandStateReport r;
  r.status = status(now_ns);
  last_published_status_ = r.status;
  r.applied_command_seq = command_seq;
  r.origin_stamp_ns = origin_ns;
  r.joints = measured_;
  r.from_hand = from_hand;
  r.setpoint_index = index;
  ++counters_.states_published;
  sink_.publish(r);
}

}  // namespace teleop::hand
