#pragma once
// A serial arm of revolute joints described by Denavit-Hartenberg parameters. Pure code.
//
// Frames: the base frame is the arm's link 0 (z up along joint 1); the flange frame is the
// last link's frame moved by `flange`. Every pose here is the flange in the base frame.
//
// Conventions (`DhConvention`), per joint i with joint angle q_i:
//  - kStandard (Denavit-Hartenberg 1955, as in Spong):
//      T_{i-1,i} = Rot_z(theta_i) Trans_z(d_i) Trans_x(a_i) Rot_x(alpha_i)
//  - kModified (Craig 1986, the one Franka publishes):
//      T_{i-1,i} = Rot_x(alpha_i) Trans_x(a_i) Rot_z(theta_i) Trans_z(d_i)
//  with theta_i = q_i + theta_offset_i in both.

#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace teleop::kinematics {

enum class DhConvention { kStandard, kModified };

struct DhJoint {
  double a = 0.0;             // m
  double alpha = 0.0;         // rad
  double d = 0.0;             // m
  double theta_offset = 0.0;  // rad, added to the joint angle
};

struct JointLimits {
  double q_min = 0.0;   // rad
  double q_max = 0.0;   // rad
  double qd_max = 0.0;  // rad/s, > 0
};

struct ArmModel {
  std::string name;
  DhConvention convention = DhConvention::kModified;
  std::vector<DhJoint> joints;
  std::vector<JointLimits> limits;  // one per joint
  /// Fixed transform from the last joint's frame to the flange.
  Eigen::Isometry3d flange = Eigen::Isometry3d::Identity();

  int dof() const { return static_cast<int>(joints.size()); }
  /// True when q has dof() finite values within [q_min, q_max] (+ tol, rad).
  bool within_limits(const Eigen::VectorXd& q, double tol = 0.0) const;
};

/// The flange pose in the base frame at joint angles q (rad, size dof(); another size aborts,
/// TELEOP_DEMAND).
Eigen::Isometry3d forward_kinematics(const ArmModel& model, const Eigen::VectorXd& q);

/// The geometric Jacobian at the flange, in the base frame: rows 0-2 map joint velocities
/// (rad/s) to the flange's linear velocity (m/s), rows 3-5 to its angular velocity (rad/s).
/// q: size dof() (another size aborts, TELEOP_DEMAND).
Eigen::Matrix<double, 6, Eigen::Dynamic> jacobian(const ArmModel& model, const Eigen::VectorXd& q);

/// Yoshikawa's manipulability sqrt(det(J J^T)) of a 6 x n Jacobian (0 at a singularity).
double manipulability(const Eigen::Matrix<double, 6, Eigen::Dynamic>& j);

/// The pose error (position in m, orientation as a rotation vector in rad, both in the base
/// frame) that moves `from` onto `to`.
Eigen::Matrix<double, 6, 1> pose_error(const Eigen::Isometry3d& from, const Eigen::Isometry3d& to);

}  // namespace teleop::kinematics
