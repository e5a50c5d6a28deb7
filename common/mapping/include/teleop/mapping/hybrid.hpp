#pragma once
// Paper 1's hybrid mapping (Section V) and the options this project adds for its future work (docs/mapping.md).
// HybridMapping is stateful but pure: no DDS, no clock, no I/O; time enters as each sample's
// stamp. teleop-mapper and teleop-map run the same object, so a test of one is a test of both.
//
// Three kinds (`--mapping`):
//   joint   Algorithms 1-4 only; α is not computed (0), mode is always joint.
//   fuzzy   recognition + pose mapping only: GT != 0 -> that grasp's pose at k; GT = 0 -> the
//           last pose is held (before any grasp: the rest pose, every joint at 0 rad clamped
//           into its range). Mode is always pose.
//   hybrid  GT = 0 -> joint-space mapping, GT != 0 -> pose mapping, switched per
//           HybridConfig::mode (stateless: the paper; latched: hysteresis).
// All three pass through the same output stage: on a switch of mapping (mode or grasp) a
// blend over blend_s from the last output, then a rate limit, then saturation into the joint
// ranges. With the defaults (blend_s = 0, no rate limit) the stage only saturates.

#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

#include "teleop/mapping/fuzzy.hpp"
#include "teleop/mapping/joint_space.hpp"
#include "teleop/mapping/pose.hpp"
#include "teleop/mapping/sah.hpp"

namespace teleop::mapping {

enum class MappingKind { kJoint, kFuzzy, kHybrid };
/// "joint", "fuzzy", "hybrid".
std::string_view mapping_kind_name(MappingKind k);
std::optional<MappingKind> mapping_kind_from_name(std::string_view name);

/// How the hybrid mapping decides between joint-space and pose mapping.
enum class SwitchMode {
  kStateless,  // the paper: per sample, GT = 0 -> joint, GT != 0 -> pose of GT
  kLatched,    // enter a grasp after enter_samples samples with α >= tau_enter and
               // k >= k_release; stay in it until its α < tau_exit or k < k_release
};
/// "stateless", "latched".
std::string_view switch_mode_name(SwitchMode m);
std::optional<SwitchMode> switch_mode_from_name(std::string_view name);

struct HybridConfig {
  SwitchMode mode = SwitchMode::kStateless;
  /// Latched: α of a grasp to enter it, in [0, 1]. Must be >= tau_exit.
  double tau_enter = 0.5;
  /// Latched: α of the latched grasp below which it is left, in [0, 1].
  double tau_exit = 0.3;
  /// Latched: consecutive samples of the same candidate grasp needed to enter it, >= 1.
  int enter_samples = 3;
  /// Latched: k below which the grasp is left (release by opening the hand), in [0, 1].
  double k_release = 0.1;
  /// On a switch of mapping, blend from the last output to the new mapping over this long,
  /// in s; 0: no blend (the paper).
  double blend_s = 0.0;
  /// No joint moves faster than this between two samples (|Δq| <= v Δt), in rad/s;
  /// 0: no rate limit (the paper).
  double max_joint_speed_rad_s = 0.0;
  bool operator==(const HybridConfig&) const = default;
};

/// Which mapping produced a command.
enum class OutputMode { kJoint, kPose };
/// "joint", "pose" (the CSV's mode column).
std::string_view output_mode_name(OutputMode m);

struct MappingResult {
  OutputMode mode = OutputMode::kJoint;
  /// The grasp whose pose is commanded (kNone in joint mode, and in fuzzy mode before the
  /// first grasp). Under latching it is the latched grasp, not necessarily this sample's GT.
  GraspType gt = GraspType::kNone;
  /// This sample's GT from α (kNone for the joint kind, which does not recognise).
  GraspType recognised = GraspType::kNone;
  /// Algorithm 5's k of `gt`, in [0, 1]; 0 in joint mode.
  double progress = 0.0;
  /// Eq. 6's memberships; all 0 for the joint kind.
  Alpha alpha{};
  /// Joint setpoints in rad, each within its joint range.
  SahJoints joints{};
};

class HybridMapping {
 public:
  /// Configs are copied. They must be valid (the config loader checks them).
  HybridMapping(MappingKind kind, const JointSpaceConfig& joint_space, const FuzzyConfig& fuzzy,
                const PoseConfig& poses, const HybridConfig& hybrid);

  /// Maps one raw glove sample stamped `stamp_ns` (ns, any epoch, non-decreasing; a stamp
  /// going back counts as no time passing), lacking the channels in `absent` (its glove
  /// model's). nullopt when the sample is refused as joint_space_mapping refuses it; a
  /// refused sample leaves the state untouched. Not thread-safe: one caller at a time.
  [[nodiscard]] std::optional<MappingResult> step(std::span<const double> raw,
                                                  std::int64_t stamp_ns,
                                                  const AbsentChannels& absent = {});

  /// Forgets the history: the next sample is mapped as if it were the first.
  void reset();

  MappingKind kind() const { return kind_; }

 private:
  /// The mapping a sample selects before the output stage.
  MappingResult select(const NormalisedGlove& g);
  GraspType latch(const Recognition& r, const NormalisedGlove& g);
  void shape_output(MappingResult& r, std::int64_t stamp_ns);

  MappingKind kind_;
  JointSpaceConfig joint_space_;
  FuzzyConfig fuzzy_;
  PoseConfig poses_;
  HybridConfig hybrid_;

  // Latching.
  GraspType latched_ = GraspType::kNone;
  GraspType candidate_ = GraspType::kNone;
  int candidate_count_ = 0;
  // Fuzzy: the pose held while GT = 0.
  std::optional<MappingResult> held_;
  // Output stage.
  bool has_last_ = false;
  std::int64_t last_stamp_ns_ = 0;
  SahJoints last_output_{};
  OutputMode last_mode_ = OutputMode::kJoint;
  GraspType last_gt_ = GraspType::kNone;
  bool blending_ = false;
  std::int64_t blend_start_ns_ = 0;
  SahJoints blend_from_{};
};

}  // namespace teleop::mapping
