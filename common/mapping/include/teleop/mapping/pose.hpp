#pragma once
// Paper 1's pose mapping (Section IV-C, Algorithm 5), as docs/mapping.md reads it:
// per grasp type an open and a closed SAH pose, and pose = open + k (closed - open) with k the
// mean normalised proximal flexion of the grasp's participating fingers. Pure functions.

#include <array>

#include "teleop/mapping/fuzzy.hpp"
#include "teleop/mapping/joint_space.hpp"
#include "teleop/mapping/sah.hpp"

namespace teleop::mapping {

/// The two limit poses of one grasp type, in rad, indexed by SahJoint. k = 0 is `open` (the
/// paper's L_max), k = 1 is `closed` (the paper's L_min); docs/mapping.md says why.
struct GraspPose {
  SahJoints open{};
  SahJoints closed{};
  bool operator==(const GraspPose&) const = default;
};

struct PoseConfig {
  /// One pair per grasp type, indexed by alpha_index() (TIe..disk). The defaults and why every
  /// interpolated pose is collision-free: docs/mapping.md.
  std::array<GraspPose, kGraspTypeCount> poses = default_poses();

  static std::array<GraspPose, kGraspTypeCount> default_poses();
  bool operator==(const PoseConfig&) const = default;
};

/// The fingers besides the thumb that take part in a grasp (docs/mapping.md): TIe, TIf {I}; TIMe, TIMf,
/// tripod {I, M}; TIMRe, TIMRf, sphere, disk {I, M, R}; kNone: none.
struct ParticipatingFingers {
  bool index = false;
  bool middle = false;
  bool ring = false;
  bool operator==(const ParticipatingFingers&) const = default;
};
ParticipatingFingers participating_fingers(GraspType g);

/// Algorithm 5's k: the mean of norm(S_P^f) over the participating fingers, in [0, 1];
/// 0 for kNone.
double grasp_progress(const NormalisedGlove& g, GraspType grasp);

/// Algorithm 5's pose: open + k (closed - open), k clamped to [0, 1], in rad. Requires
/// grasp != kNone (kNone aborts, TELEOP_DEMAND).
SahJoints pose_mapping(GraspType grasp, double k, const PoseConfig& c);

}  // namespace teleop::mapping
