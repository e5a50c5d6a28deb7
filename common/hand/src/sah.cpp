#include "teleop/hand/sah.hpp"

#include <numbers>

namespace teleop::hand {

std::string_view sah_joint_name(std::size_t joint) {
  static constexpr std::array<std::string_view, kSahJointCount> kNames = {
      "thumb_base",     "thumb_abduction", "thumb_proximal",   "thumb_medium",    "index_abduction",
      "index_proximal", "index_medium",    "middle_abduction", "middle_proximal", "middle_medium",
      "ring_abduction", "ring_proximal",   "ring_medium"};
  return joint < kNames.size() ? kNames[joint] : std::string_view("unknown");
}

std::array<Range, kSahJointCount> sah_joint_ranges() {
  constexpr double deg = std::numbers::pi / 180.0;
  const Range flex{0.0, 90.0 * deg};
  const Range abd{-15.0 * deg, 15.0 * deg};
  return {Range{0.0, 90.0 * deg},  // thumb base (roll)
          abd,                     // thumb abduction
          flex,
          flex,  // thumb proximal, medium
          abd,
          flex,
          flex,  // index
          abd,
          flex,
          flex,  // middle
          abd,
          flex,
          flex};  // ring
}

}  // namespace teleop::hand
