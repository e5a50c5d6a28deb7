#include "teleop/kinematics/arm_model.hpp"

#include <cmath>

#include "teleop/core/demand.hpp"

namespace teleop::kinematics {
namespace {

/// The transform of joint i's link at joint angle q.
Eigen::Isometry3d link_transform(DhConvention convention, const DhJoint& j, double q) {
  const double theta = q + j.theta_offset;
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  if (convention == DhConvention::kStandard) {
    t.rotate(Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()));
    t.translate(Eigen::Vector3d(0.0, 0.0, j.d));
    t.translate(Eigen::Vector3d(j.a, 0.0, 0.0));
    t.rotate(Eigen::AngleAxisd(j.alpha, Eigen::Vector3d::UnitX()));
  } else {
    t.rotate(Eigen::AngleAxisd(j.alpha, Eigen::Vector3d::UnitX()));
    t.translate(Eigen::Vector3d(j.a, 0.0, 0.0));
    t.rotate(Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()));
    t.translate(Eigen::Vector3d(0.0, 0.0, j.d));
  }
  return t;
}

}  // namespace

bool ArmModel::within_limits(const Eigen::VectorXd& q, double tol) const {
  if (q.size() != dof() || !q.allFinite()) return false;
  for (int i = 0; i < dof(); ++i) {
    const auto& l = limits[static_cast<std::size_t>(i)];
    if (q[i] < l.q_min - tol || q[i] > l.q_max + tol) return false;
  }
  return true;
}

Eigen::Isometry3d forward_kinematics(const ArmModel& model, const Eigen::VectorXd& q) {
  TELEOP_DEMAND(q.size() == model.dof(), "forward_kinematics: q has one entry per joint");
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (int i = 0; i < model.dof(); ++i) {
    t = t * link_transform(model.convention, model.joints[static_cast<std::size_t>(i)], q[i]);
  }
  return t * model.flange;
}

Eigen::Matrix<double, 6, Eigen::Dynamic> jacobian(const ArmModel& model, const Eigen::VectorXd& q) {
  TELEOP_DEMAND(q.size() == model.dof(), "jacobian: q has one entry per joint");
  const int n = model.dof();
  // Each joint turns about the z axis of the frame it drives: in the standard convention
  // that is the previous link's frame (before its own transform), in the modified one the
  // frame after Rot_x(alpha) Trans_x(a) Rot_z(theta), whose z equals that of the link frame.
  std::vector<Eigen::Vector3d> axes(static_cast<std::size_t>(n));
  std::vector<Eigen::Vector3d> origins(static_cast<std::size_t>(n));
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (int i = 0; i < n; ++i) {
    const auto idx = static_cast<std::size_t>(i);
    const Eigen::Isometry3d link = link_transform(model.convention, model.joints[idx], q[i]);
    if (model.convention == DhConvention::kStandard) {
      axes[idx] = t.linear().col(2);
      origins[idx] = t.translation();
      t = t * link;
    } else {
      t = t * link;
      axes[idx] = t.linear().col(2);
      origins[idx] = t.translation();
    }
  }
  const Eigen::Vector3d p = (t * model.flange).translation();
  Eigen::Matrix<double, 6, Eigen::Dynamic> j(6, n);
  for (int i = 0; i < n; ++i) {
    const auto idx = static_cast<std::size_t>(i);
    j.block<3, 1>(0, i) = axes[idx].cross(p - origins[idx]);
    j.block<3, 1>(3, i) = axes[idx];
  }
  return j;
}

double manipulability(const Eigen::Matrix<double, 6, Eigen::Dynamic>& j) {
  const double det = (j * j.transpose()).determinant();
  return det > 0.0 ? std::sqrt(det) : 0.0;
}

Eigen::Matrix<double, 6, 1> pose_error(const Eigen::Isometry3d& from, const Eigen::Isometry3d& to) {
  Eigen::Matrix<double, 6, 1> e;
  e.head<3>() = to.translation() - from.translation();
  const Eigen::AngleAxisd r(to.linear() * from.linear().transpose());
  e.tail<3>() = r.axis() * r.angle();
  return e;
}

}  // namespace teleop::kinematics
