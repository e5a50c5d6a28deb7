#include "teleop/mapping/pose.hpp"

#include <algorithm>

#include "teleop/core/demand.hpp"

namespace teleop::mapping {
namespace {

// The joints of a pose, in Fig. 1 order:
//  thumb base, thumb abd, thumb prox, thumb med, index abd/prox/med, middle abd/prox/med,
//  ring abd/prox/med. Values in rad with four decimals (so the YAML file can state them
//  exactly); 1.5707 and 0.2617 stand for 90 and 15 deg, just inside the nominal ranges.
// Design rules (docs/mapping.md, checked by tests/unit/mapping/pose_test.cpp): abduction
// joints and thumb base/abduction equal in open and closed; flexion closed >= open;
// non-participating fingers fully extended in both; index abduction >= middle + 6 deg and
// ring <= middle - 6 deg.
GraspPose pose(SahJoints open, SahJoints closed) { return {open, closed}; }

}  // namespace

std::array<GraspPose, kGraspTypeCount> PoseConfig::default_poses() {
  return {
      // clang-format off
      // TIe: thumb-index pinch, fingers extended; middle and ring extended, spread away.
      pose({1.2217, 0.0, 0.1745, 0.0873, 0.0873, 0.1745, 0.0873, -0.0873, 0.0, 0.0, -0.2617, 0.0, 0.0},
           {1.2217, 0.0, 0.7854, 0.2617, 0.0873, 0.8727, 0.1745, -0.0873, 0.0, 0.0, -0.2617, 0.0, 0.0}),
      // TIf: thumb-index pinch, fingers flexed; middle and ring extended, spread away.
      pose({1.2217, 0.0, 0.1745, 0.3491, 0.0873, 0.1745, 0.6109, -0.0873, 0.0, 0.0, -0.2617, 0.0, 0.0},
           {1.2217, 0.0, 0.6981, 0.8727, 0.0873, 0.7854, 1.2217, -0.0873, 0.0, 0.0, -0.2617, 0.0, 0.0}),
      // TIMe: thumb against index and middle, extended; ring extended, spread away.
      pose({1.3963, 0.0, 0.1745, 0.0873, 0.1396, 0.1745, 0.0873, 0.0, 0.1745, 0.0873, -0.2617, 0.0, 0.0},
           {1.3963, 0.0, 0.8727, 0.2617, 0.1396, 0.8727, 0.1745, 0.0, 0.8727, 0.1745, -0.2617, 0.0, 0.0}),
      // TIMf: thumb against index and middle, flexed; ring extended, spread away.
      pose({1.3963, 0.0, 0.1745, 0.3491, 0.1396, 0.1745, 0.6109, 0.0, 0.1745, 0.6109, -0.2617, 0.0, 0.0},
           {1.3963, 0.0, 0.7854, 0.8727, 0.1396, 0.7854, 1.2217, 0.0, 0.7854, 1.2217, -0.2617, 0.0, 0.0}),
      // TIMRe: thumb against three fingers side by side, extended.
      pose({1.5707, 0.0, 0.1745, 0.0873, 0.1396, 0.1745, 0.0873, 0.0, 0.1745, 0.0873, -0.1396, 0.1745, 0.0873},
           {1.5707, 0.0, 0.7854, 0.2617, 0.1396, 0.8727, 0.1745, 0.0, 0.8727, 0.1745, -0.1396, 0.8727, 0.1745}),
      // TIMRf: thumb against three fingers side by side, flexed.
      pose({1.5707, 0.0, 0.1745, 0.3491, 0.1396, 0.1745, 0.6109, 0.0, 0.1745, 0.6109, -0.1396, 0.1745, 0.6109},
           {1.5707, 0.0, 0.6981, 0.8727, 0.1396, 0.7854, 1.2217, 0.0, 0.7854, 1.2217, -0.1396, 0.7854, 1.2217}),
      // tripod: circular: thumb, index and middle tips on a circle; ring extended, spread away.
      pose({1.5707, 0.1745, 0.1745, 0.2617, 0.2094, 0.2617, 0.3491, -0.0349, 0.2617, 0.3491, -0.2617, 0.0, 0.0},
           {1.5707, 0.1745, 0.7854, 0.5236, 0.2094, 0.8727, 0.6981, -0.0349, 0.8727, 0.6981, -0.2617, 0.0, 0.0}),
      // sphere: circular: four tips on a circle, fingers spread and flexed.
      pose({1.5707, 0.1745, 0.1745, 0.3491, 0.2617, 0.2617, 0.4363, 0.0, 0.2617, 0.4363, -0.2617, 0.2617, 0.4363},
           {1.5707, 0.1745, 0.6109, 0.7854, 0.2617, 0.9599, 1.0472, 0.0, 0.9599, 1.0472, -0.2617, 0.9599, 1.0472}),
      // disk: circular: four tips on a circle, fingers spread and extended.
      pose({1.5707, 0.1745, 0.0873, 0.0873, 0.2617, 0.1745, 0.0873, 0.0, 0.1745, 0.0873, -0.2617, 0.1745, 0.0873},
           {1.5707, 0.1745, 0.6981, 0.2617, 0.2617, 0.7854, 0.3491, 0.0, 0.7854, 0.3491, -0.2617, 0.7854, 0.3491}),
      // clang-format on
  };
}

ParticipatingFingers participating_fingers(GraspType g) {
  switch (g) {
    case GraspType::kTIe:
    case GraspType::kTIf:
      return {true, false, false};
    case GraspType::kTIMe:
    case GraspType::kTIMf:
    case GraspType::kTripod:
      return {true, true, false};
    case GraspType::kTIMRe:
    case GraspType::kTIMRf:
    case GraspType::kSphere:
    case GraspType::kDisk:
      return {true, true, true};
    case GraspType::kNone:
      break;
  }
  return {};
}

double grasp_progress(const NormalisedGlove& g, GraspType grasp) {
  const ParticipatingFingers f = participating_fingers(grasp);
  double sum = 0.0;
  int n = 0;
  if (f.index) sum += g.index_proximal, ++n;
  if (f.middle) sum += g.middle_proximal, ++n;
  if (f.ring) sum += g.ring_proximal, ++n;
  return n == 0 ? 0.0 : saturate(sum / n);
}

SahJoints pose_mapping(GraspType grasp, double k, const PoseConfig& c) {
  TELEOP_DEMAND(grasp != GraspType::kNone, "pose_mapping: a grasp was recognised");
  const GraspPose& p = c.poses[alpha_index(grasp)];
  const double t = saturate(k);
  SahJoints out{};
  for (std::size_t j = 0; j < kSahJointCount; ++j) {
    out[j] = p.open[j] + t * (p.closed[j] - p.open[j]);
  }
  return out;
}

}  // namespace teleop::mapping
