#pragma once
// The CyberGlove as paper 1 (Colasanto et al.) uses it, and the SAH hand's names the
// mapping computes in (teleop/hand/sah.hpp).

#include <array>
#include <cstddef>

#include "teleop/hand/sah.hpp"

namespace teleop::mapping {

// The SAH hand's model (joints, their ranges) lives with the hand profiles in teleop::hand;
// the mapping computes in its terms.
using hand::kSahJointCount;
using hand::Range;
using hand::SahJoint;
using hand::SahJoints;
using enum hand::SahJoint;

/// Which glove channel carries each sensor that paper 1's mappings read (Fig. 3 ids).
/// Data, not code: another glove is another layout.
struct GloveLayout {
  std::size_t channel_count = 22;
  std::size_t thumb_base = 2;              // S_B^T (c): thumb roll
  std::size_t thumb_index_abduction = 3;   // S_A^TI (d)
  std::size_t thumb_medium = 4;            // S_M^T (e)
  std::size_t thumb_distal = 5;            // S_D^T (f)
  std::size_t index_proximal = 6;          // S_P^I (g)
  std::size_t index_medium = 7;            // S_M^I (h)
  std::size_t index_distal = 8;            // S_D^I (i)
  std::size_t index_middle_abduction = 9;  // S_A^IM (j)
  std::size_t middle_proximal = 10;        // S_P^M (k)
  std::size_t middle_medium = 11;          // S_M^M (l)
  std::size_t middle_distal = 12;          // S_D^M (m)
  std::size_t middle_ring_abduction = 13;  // S_A^MR (n)
  std::size_t ring_proximal = 14;          // S_P^R (o)
  std::size_t ring_medium = 15;            // S_M^R (p)
  std::size_t ring_distal = 16;            // S_D^R (q)
  bool operator==(const GloveLayout&) const = default;

  /// Every channel index the mappings read, for validation.
  std::array<std::size_t, 15> channels() const {
    return {thumb_base,      thumb_index_abduction, thumb_medium,  thumb_distal,
            index_proximal,  index_medium,          index_distal,  index_middle_abduction,
            middle_proximal, middle_medium,         middle_distal, middle_ring_abduction,
            ring_proximal,   ring_medium,           ring_distal};
  }
};

}  // namespace teleop::mapping
