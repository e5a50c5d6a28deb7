#pragma once
// Paper 1's joint-space mapping (Section III, Algorithms 1-4), as docs/mapping.md
// reads it. Pure functions: no state, no clock, no I/O.

#include <bitset>
#include <optional>
#include <span>
#include <vector>

#include "teleop/mapping/sah.hpp"

namespace teleop::mapping {

/// Parameters of the joint-space mapping.
struct JointSpaceConfig {
  GloveLayout layout;
  /// Per glove channel: [x_min, x_max] in raw counts (calibration). 0..255 until calibrated.
  std::vector<Range> channel_ranges = std::vector<Range>(22, Range{0.0, 255.0});
  /// Per SAH joint: [y_min, y_max] in rad, the range actually reachable.
  std::array<Range, kSahJointCount> joint_ranges = default_sah_joint_ranges();
  /// µ of Algorithm 2, the least separation between neighbouring fingers' abduction, in deg.
  double mu_deg = 6.0;

  /// Nominal SAH ranges (rad): hand::sah_joint_ranges().
  static std::array<Range, kSahJointCount> default_sah_joint_ranges() {
    return hand::sah_joint_ranges();
  }
  bool operator==(const JointSpaceConfig&) const = default;
};

/// Sat(x): clamps to [0, 1].
double saturate(double x);
/// norm_c(x) = Sat((x - x_min) / (x_max - x_min)). Requires x_max > x_min.
double normalise(double raw, const Range& calibration);
/// scale_j(y) = y_min + y (y_max - y_min).
double scale(double y, const Range& joint_range);

/// The normalised glove values the mappings read, each in [0, 1].
struct NormalisedGlove {
  double thumb_base, thumb_index_abduction, thumb_medium, thumb_distal;
  double index_proximal, index_medium, index_distal, index_middle_abduction;
  double middle_proximal, middle_medium, middle_distal, middle_ring_abduction;
  double ring_proximal, ring_medium, ring_distal;
};

/// The channels a glove sample lacks (bit c: channel c), as the sample's glove model says:
/// none for a 22-sensor CyberGlove, the four finger DIP channels for the 18-sensor one
/// (docs/cyberglove.md). Never read from the values: no count means "absent".
using AbsentChannels = std::bitset<32>;

/// Normalises the channels of one raw glove sample. A distal channel in `absent` reads as
/// the same finger's medium channel (its value is not read). Returns nullopt when the
/// sample has the wrong number of channels, the layout names a channel beyond it, any other
/// channel the mapping reads is in `absent`, or one it reads is not finite (garbage is never
/// mapped). Requires x_max > x_min for every channel (the loader checks it).
[[nodiscard]] std::optional<NormalisedGlove> normalise_glove(std::span<const double> raw,
                                                             const JointSpaceConfig& config,
                                                             const AbsentChannels& absent = {});

// Algorithms 1-4. Each writes only the joints it owns into `out`.
/// Algorithm 1: proximal and medium flexion of index, middle and ring.
void flexion_mapping(const NormalisedGlove& g, const JointSpaceConfig& c, SahJoints& out);
/// Algorithm 2: abduction of index, middle and ring with the µ separation rule.
void abduction_mapping(const NormalisedGlove& g, const JointSpaceConfig& c, SahJoints& out);
/// Algorithm 3: thumb proximal and medium flexion.
void thumb_flexion_mapping(const NormalisedGlove& g, const JointSpaceConfig& c, SahJoints& out);
/// Algorithm 4: thumb base (roll) and thumb abduction, coupled.
void thumb_base_abduction_mapping(const NormalisedGlove& g, const JointSpaceConfig& c,
                                  SahJoints& out);

/// Algorithms 1-4 on an already normalised sample: all 13 SAH joints in rad, each within its
/// joint range.
SahJoints joint_space_mapping(const NormalisedGlove& g, const JointSpaceConfig& config);

/// The whole joint-space mapping: all 13 SAH joints in rad, each within its joint range.
/// nullopt when the sample is rejected (see normalise_glove).
[[nodiscard]] std::optional<SahJoints> joint_space_mapping(std::span<const double> raw,
                                                           const JointSpaceConfig& config,
                                                           const AbsentChannels& absent = {});

}  // namespace teleop::mapping
