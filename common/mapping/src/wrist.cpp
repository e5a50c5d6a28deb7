#include "teleop/mapping/wrist.hpp"

#include <cmath>

namespace teleop::mapping {

std::optional<ArmTarget> absolute_wrist_mapping(const WristPoseInput& wrist,
                                                const WristMappingConfig& config) {
  if (!wrist.position.allFinite() || !wrist.orientation.coeffs().allFinite()) {
    return std::nullopt;
  }
  if (std::abs(wrist.orientation.norm() - 1.0) > 1e-3) return std::nullopt;
  ArmTarget target;
  const Eigen::Vector3d moved =
      config.arm_origin + config.translation_scale * (wrist.position - config.tracker_origin);
  target.position = moved.cwiseMax(config.workspace_min).cwiseMin(config.workspace_max);
  target.orientation = wrist.orientation.normalized();
  target.engaged = wrist.deadman;
  return target;
}

}  // namespace teleop::mapping
