#include "teleop/hand/simulated_joints.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "teleop/core/demand.hpp"

namespace teleop::hand {

SimulatedJoints::SimulatedJoints(const HandProfile& profile, std::optional<double> time_constant_ms,
                                 std::optional<double> max_speed)
    : profile_(profile),
      tau_s_(time_constant_ms.value_or(profile.time_constant_ms) * 1e-3),
      max_speed_(profile.joint_count()),
      position_(profile.joint_count()),
      setpoint_(profile.joint_count()) {
  // The loaders validate user input: these are the caller's preconditions.
  TELEOP_DEMAND(!check_hand_profile(profile) && tau_s_ >= 0.0 && (!max_speed || *max_speed > 0.0),
                "SimulatedJoints: a checked profile, a time constant >= 0, a speed > 0");
  for (std::size_t j = 0; j < position_.size(); ++j) {
    max_speed_[j] = max_speed.value_or(profile.joints[j].max_speed);
    position_[j] = profile.joints[j].range.min;
  }
  setpoint_ = position_;
}

void SimulatedJoints::set_setpoint(std::span<const double> values) {
  TELEOP_DEMAND(values.size() == setpoint_.size(), "set_setpoint: one value per joint");
  for (std::size_t j = 0; j < setpoint_.size(); ++j) {
    const Range& r = profile_.joints[j].range;
    setpoint_[j] = std::clamp(values[j], r.min, r.max);
  }
}

void SimulatedJoints::advance(double dt_s) {
  if (!(dt_s > 0.0)) return;
  const double follow = tau_s_ > 0.0 ? 1.0 - std::exp(-dt_s / tau_s_) : 1.0;
  for (std::size_t j = 0; j < position_.size(); ++j) {
    const double limit = max_speed_[j] * dt_s;
    position_[j] += std::clamp((setpoint_[j] - position_[j]) * follow, -limit, limit);
  }
}

}  // namespace teleop::hand
