#pragma once
// The Schunk SAH hand: its commanded joints, their names and nominal ranges. The hand's
// profile, shared by the mapping (what it computes), the hand server (what it saturates to)
// and the simulated hand (what it accepts). Pure data.

#include <array>
#include <cstddef>
#include <string_view>

namespace teleop::hand {

/// SAH joint ids as in paper 1, Fig. 1. The distal joints are coupled to the medium ones
/// in hardware and are not commanded.
enum SahJoint : std::size_t {
  kThumbBase = 0,        // J_B^T
  kThumbAbduction = 1,   // J_A^T
  kThumbProximal = 2,    // J_P^T
  kThumbMedium = 3,      // J_M^T
  kIndexAbduction = 4,   // J_A^I
  kIndexProximal = 5,    // J_P^I
  kIndexMedium = 6,      // J_M^I
  kMiddleAbduction = 7,  // J_A^M
  kMiddleProximal = 8,   // J_P^M
  kMiddleMedium = 9,     // J_M^M
  kRingAbduction = 10,   // J_A^R
  kRingProximal = 11,    // J_P^R
  kRingMedium = 12,      // J_M^R
};
constexpr std::size_t kSahJointCount = 13;

/// Joint values of the SAH hand in rad, indexed by SahJoint.
using SahJoints = std::array<double, kSahJointCount>;

/// A closed interval [min, max]; for a joint, in rad.
struct Range {
  double min = 0.0;
  double max = 1.0;
  bool operator==(const Range&) const = default;
};

/// The joint's snake_case name ("thumb_base", ..., "ring_medium"), for messages.
std::string_view sah_joint_name(std::size_t joint);

/// Nominal SAH joint ranges in rad: thumb base 0..90 deg, abductions -15..15 deg, flexions
/// 0..90 deg (config/mapping/sah_cyberglove.yaml names their source).
std::array<Range, kSahJointCount> sah_joint_ranges();

}  // namespace teleop::hand
