#pragma once
// Damped-least-squares differential inverse kinematics with joint limits. Pure code.
//
// One step, at joint angles q, toward a target flange pose:
//  1. the pose error e (pose_error) becomes a Cartesian velocity v = K e, its linear and
//     angular parts clamped to max_linear_speed / max_angular_speed;
//  2. qd = J^T (J J^T + lambda^2 I)^-1 v, where the damping lambda is 0 while the
//     manipulability w is at least manipulability_threshold w0 and grows as
//     lambda = damping_max (1 - w / w0) below it (Nakamura's variable damping), so the
//     joint speeds stay bounded through a singularity at the price of a tracking error;
//  3. for a redundant arm (dof > 6), + (I - J# J) nullspace_gain (posture - q): the
//     self-motion pulls toward the posture without disturbing the end effector;
//  4. the whole qd is scaled down (direction kept) until every |qd_i| <= qd_max_i;
//  5. each joint's qd_i is then cut so that q_i + qd_i dt stays within
//     [q_min + limit_margin, q_max - limit_margin] (a joint already inside the margin may
//     only move back out of it, never further in).

#include <Eigen/Geometry>

#include "teleop/kinematics/arm_model.hpp"

namespace teleop::kinematics {

struct IkConfig {
  double position_gain = 20.0;             // 1/s: m/s of commanded speed per m of error
  double orientation_gain = 20.0;          // 1/s: rad/s per rad of error
  double max_linear_speed = 0.5;           // m/s
  double max_angular_speed = 2.0;          // rad/s
  double damping_max = 0.05;               // lambda at w = 0
  double manipulability_threshold = 0.01;  // w0: below it damping grows
  double nullspace_gain = 1.0;             // 1/s, toward the posture (dof > 6 only)
  double limit_margin = 0.02;              // rad kept clear of every position limit

  bool operator==(const IkConfig&) const = default;
};

struct IkStep {
  Eigen::VectorXd qd;                 // rad/s, within every limit as described above
  Eigen::Matrix<double, 6, 1> error;  // the pose error the step started from (m, rad)
  double manipulability = 0.0;        // w at q
  double damping = 0.0;               // lambda used
  bool singular = false;              // w < manipulability_threshold
  bool velocity_limited = false;      // step 4 scaled qd down
  bool position_limited = false;      // step 5 cut a joint
};

/// One IK step of duration dt (s, > 0). `posture`: the nullspace target (size dof()), or
/// nullptr for none. q must be finite and of size dof() (a wrong size or dt <= 0 aborts,
/// TELEOP_DEMAND).
IkStep ik_step(const ArmModel& model, const Eigen::VectorXd& q, const Eigen::Isometry3d& target,
               double dt, const IkConfig& config, const Eigen::VectorXd* posture = nullptr);

/// Scales qd down (direction kept) so that it is within qd_max and then cuts it as step 5
/// above; returns {velocity_limited, position_limited}.
std::pair<bool, bool> limit_joint_velocity(const ArmModel& model, const Eigen::VectorXd& q,
                                           Eigen::VectorXd& qd, double dt, double limit_margin);

}  // namespace teleop::kinematics
