#pragma once
// The SIMULATED hand's joints (teleop-hand-sim): each joint (or servo motor) follows its
// setpoint through a first-order lag, x' = (setpoint - x) / tau, and never faster than its
// speed limit, |x'| <= max_speed; with tau = 0 it moves straight at its speed limit. Both
// from the hand profile (time_constant_ms, max_speed per joint) unless overridden. Pure code:
// time is an argument. Not thread-safe.

#include <optional>
#include <span>

#include "teleop/hand/profile.hpp"

namespace teleop::hand {

class SimulatedJoints {
 public:
  /// Starts at each joint's lower limit, holding there. `time_constant_ms` (>= 0) and
  /// `max_speed` (> 0, units/s, every joint) replace the profile's when given.
  /// @pre a valid profile (check_hand_profile), overrides in range (aborts otherwise).
  explicit SimulatedJoints(const HandProfile& profile,
                           std::optional<double> time_constant_ms = std::nullopt,
                           std::optional<double> max_speed = std::nullopt);

  /// A new setpoint, clamped into the joint limits. @pre values.size() == joint count.
  void set_setpoint(std::span<const double> values);
  /// Holds where the joints are now: the setpoint becomes the position.
  void hold() { setpoint_ = position_; }
  /// Lets `dt_s` (>= 0) pass: every joint moves toward its setpoint. The lag is integrated
  /// exactly (a step of (setpoint - x)(1 - exp(-dt / tau))), then cut to max_speed * dt: no
  /// overshoot, and the joints stay within their limits.
  void advance(double dt_s);

  const JointVector& position() const { return position_; }
  const JointVector& setpoint() const { return setpoint_; }
  double time_constant_s() const { return tau_s_; }

 private:
  HandProfile profile_;
  double tau_s_;
  JointVector max_speed_;
  JointVector position_;
  JointVector setpoint_;
};

}  // namespace teleop::hand
