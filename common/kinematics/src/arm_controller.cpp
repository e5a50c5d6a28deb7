#include "teleop/kinematics/arm_controller.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "teleop/core/demand.hpp"

namespace teleop::kinematics {

const char* arm_mode_name(ArmMode m) {
  switch (m) {
    case ArmMode::kNoCommand:
      return "NO_COMMAND";
    case ArmMode::kTracking:
      return "TRACKING";
    case ArmMode::kHolding:
      return "HOLDING";
    case ArmMode::kStale:
      return "STALE_COMMAND";
  }
  return "UNKNOWN";
}

ArmController::ArmController(ArmModel model, Eigen::VectorXd home, Eigen::VectorXd posture,
                             ControllerConfig config)
    : model_(std::move(model)),
      posture_(std::move(posture)),
      config_(std::move(config)),
      q_(std::move(home)),
      qd_(Eigen::VectorXd::Zero(model_.dof())),
      ramp_from_(Eigen::VectorXd::Zero(model_.dof())) {
  TELEOP_DEMAND(model_.within_limits(q_) && model_.within_limits(posture_),
                "ArmController: home and posture within the joint limits (the loader checks them)");
  flange_ = forward_kinematics(model_, q_);
  target_ = flange_;
  manipulability_ = kinematics::manipulability(jacobian(model_, q_));
}

CommandResult ArmController::command(const Eigen::Vector3d& position,
                                     const Eigen::Quaterniond& orientation, bool engaged,
                                     std::int64_t now_ns) {
  if (!position.allFinite() || !orientation.coeffs().allFinite() ||
      std::abs(orientation.norm() - 1.0) > 1e-3) {
    ++events_.refused_commands;
    return CommandResult::kRefusedInvalid;
  }
  if ((position.array() < config_.workspace_min.array()).any() ||
      (position.array() > config_.workspace_max.array()).any()) {
    ++events_.refused_commands;
    return CommandResult::kRefusedWorkspace;
  }
  target_ = Eigen::Translation3d(position) * orientation.normalized();
  engaged_ = engaged;
  have_command_ = true;
  link_lost_ = false;
  last_command_ns_ = now_ns;
  return CommandResult::kAccepted;
}

void ArmController::link_lost() {
  ++events_.link_lost_events;
  link_lost_ = true;
}

ArmMode ArmController::evaluate(std::int64_t now_ns) const {
  if (!have_command_) return ArmMode::kNoCommand;
  if (link_lost_ ||
      static_cast<double>(now_ns - last_command_ns_) * 1e-9 > config_.command_timeout_s) {
    return ArmMode::kStale;
  }
  return engaged_ ? ArmMode::kTracking : ArmMode::kHolding;
}

void ArmController::step(double dt, std::int64_t now_ns) {
  TELEOP_DEMAND(dt > 0.0, "ArmController::step: dt > 0");
  const ArmMode next = evaluate(now_ns);
  if (mode_ == ArmMode::kTracking && next != ArmMode::kTracking) {
    ramp_from_ = qd_;
    ramp_elapsed_s_ = 0.0;
  }
  mode_ = next;

  bool singular = false, velocity_limited = false, position_limited = false;
  if (mode_ == ArmMode::kTracking) {
    const IkStep s = ik_step(model_, q_, target_, dt, config_.ik, &posture_);
    qd_ = s.qd;
    manipulability_ = s.manipulability;
    singular = s.singular;
    velocity_limited = s.velocity_limited;
    position_limited = s.position_limited;
  } else {
    ramp_elapsed_s_ += dt;
    const double k = std::max(0.0, 1.0 - ramp_elapsed_s_ / config_.stop_time_s);
    qd_ = ramp_from_ * k;
    if (k == 0.0) ramp_from_.setZero();
    std::tie(velocity_limited, position_limited) =
        limit_joint_velocity(model_, q_, qd_, dt, config_.ik.limit_margin);
    if (!qd_.isZero(0.0)) {
      manipulability_ = kinematics::manipulability(jacobian(model_, q_));
      singular = manipulability_ < config_.ik.manipulability_threshold;
    } else {
      singular = was_singular_;  // standing still: nothing new
    }
  }
  q_ += qd_ * dt;
  for (int i = 0; i < model_.dof(); ++i) {  // exact bounds, whatever rounding did
    const auto& l = model_.limits[static_cast<std::size_t>(i)];
    q_[i] = std::clamp(q_[i], l.q_min, l.q_max);
  }
  flange_ = forward_kinematics(model_, q_);

  if (singular && !was_singular_) ++events_.singularity_events;
  if (velocity_limited && !was_velocity_limited_) ++events_.velocity_limit_events;
  if (position_limited && !was_position_limited_) ++events_.joint_limit_events;
  was_singular_ = singular;
  was_velocity_limited_ = velocity_limited;
  was_position_limited_ = position_limited;
}

}  // namespace teleop::kinematics
