#include "teleop/kinematics/ik.hpp"

#include <algorithm>
#include <cmath>

#include "teleop/core/demand.hpp"

namespace teleop::kinematics {
namespace {

Eigen::Vector3d clamp_norm(const Eigen::Vector3d& v, double max_norm) {
  const double n = v.norm();
  return n > max_norm ? Eigen::Vector3d(v * (max_norm / n)) : v;
}

}  // namespace

std::pair<bool, bool> limit_joint_velocity(const ArmModel& model, const Eigen::VectorXd& q,
                                           Eigen::VectorXd& qd, double dt, double limit_margin) {
  bool velocity_limited = false;
  bool position_limited = false;
  double scale = 1.0;
  for (int i = 0; i < model.dof(); ++i) {
    const double ratio = std::abs(qd[i]) / model.limits[static_cast<std::size_t>(i)].qd_max;
    scale = std::max(scale, ratio);
  }
  if (scale > 1.0) {
    qd /= scale;
    velocity_limited = true;
  }
  for (int i = 0; i < model.dof(); ++i) {
    const auto& l = model.limits[static_cast<std::size_t>(i)];
    const double lo = std::max(-l.qd_max, std::min(0.0, (l.q_min + limit_margin - q[i]) / dt));
    const double hi = std::min(l.qd_max, std::max(0.0, (l.q_max - limit_margin - q[i]) / dt));
    const double cut = std::clamp(qd[i], lo, hi);
    if (cut != qd[i]) position_limited = true;
    qd[i] = cut;
  }
  return {velocity_limited, position_limited};
}

IkStep ik_step(const ArmModel& model, const Eigen::VectorXd& q, const Eigen::Isometry3d& target,
               double dt, const IkConfig& config, const Eigen::VectorXd* posture) {
  TELEOP_DEMAND(q.size() == model.dof(), "ik_step: q has one entry per joint");
  TELEOP_DEMAND(dt > 0.0, "ik_step: dt > 0");
  const int n = model.dof();
  IkStep out;
  const Eigen::Matrix<double, 6, Eigen::Dynamic> j = jacobian(model, q);
  out.error = pose_error(forward_kinematics(model, q), target);
  Eigen::Matrix<double, 6, 1> v;
  v.head<3>() = clamp_norm(config.position_gain * out.error.head<3>(), config.max_linear_speed);
  v.tail<3>() = clamp_norm(config.orientation_gain * out.error.tail<3>(), config.max_angular_speed);

  out.manipulability = manipulability(j);
  const double w0 = config.manipulability_threshold;
  out.singular = out.manipulability < w0;
  out.damping = out.singular ? config.damping_max * (1.0 - out.manipulability / w0) : 0.0;
  // J# = J^T (J J^T + lambda^2 I)^-1; LDLT of the 6 x 6 SPD(ish) matrix. A tiny floor keeps
  // the solve defined at an exact singularity even with damping_max = 0.
  const double lambda2 = std::max(out.damping * out.damping, 1e-12);
  const Eigen::Matrix<double, 6, 6> jjt =
      j * j.transpose() + lambda2 * Eigen::Matrix<double, 6, 6>::Identity();
  const Eigen::LDLT<Eigen::Matrix<double, 6, 6>> solver(jjt);
  out.qd = j.transpose() * solver.solve(v);
  if (n > 6 && posture != nullptr && config.nullspace_gain > 0.0) {
    const Eigen::MatrixXd j_pinv =
        j.transpose() * solver.solve(Eigen::Matrix<double, 6, 6>::Identity());
    const Eigen::MatrixXd null = Eigen::MatrixXd::Identity(n, n) - j_pinv * j;
    out.qd += null * (config.nullspace_gain * (*posture - q));
  }
  if (!out.qd.allFinite()) out.qd = Eigen::VectorXd::Zero(n);
  std::tie(out.velocity_limited, out.position_limited) =
      limit_joint_velocity(model, q, out.qd, dt, config.limit_margin);
  return out;
}

}  // namespace teleop::kinematics
