#pragma once
// Wrist pose -> arm end-effector target. Pure code.
//
// This is the absolute offset mapping: the target is the arm's reference point moved by the
// wrist's displacement from the tracker's reference point, with the wrist's orientation.
// Paper 2's relative mapping with re-anchoring at each dead-man press is its own piece of work
// (see the issue "Arm: wrist tracking, relative teleoperation ...").

#include <Eigen/Geometry>
#include <optional>

namespace teleop::mapping {

struct WristPoseInput {
  Eigen::Vector3d position;        // m, tracker frame
  Eigen::Quaterniond orientation;  // tracker frame, must be a unit quaternion
  bool deadman = false;
};

struct ArmTarget {
  Eigen::Vector3d position;        // m, arm base frame
  Eigen::Quaterniond orientation;  // arm base frame, unit
  bool engaged = false;
};

struct WristMappingConfig {
  Eigen::Vector3d tracker_origin = Eigen::Vector3d::Zero();       // m, tracker frame
  Eigen::Vector3d arm_origin = Eigen::Vector3d(0.5, 0.0, 0.4);    // m, arm base frame
  double translation_scale = 1.0;                                 // arm m per wrist m
  /// Axis-aligned workspace box in the arm base frame, m; targets are saturated into it.
  Eigen::Vector3d workspace_min = Eigen::Vector3d(0.2, -0.5, 0.1);
  Eigen::Vector3d workspace_max = Eigen::Vector3d(0.8, 0.5, 0.8);
};

/// nullopt when the input is not finite or its quaternion is not unit within 1e-3.
[[nodiscard]] std::optional<ArmTarget> absolute_wrist_mapping(const WristPoseInput& wrist,
                                                              const WristMappingConfig& config);

}  // namespace teleop::mapping
