// The SAH hand's profile: joint names and nominal ranges.

#include "teleop/hand/sah.hpp"

#include <gtest/gtest.h>

#include <numbers>
#include <set>
#include <string>

#include "teleop/can/codec.hpp"

namespace teleop::hand {
namespace {

TEST(SahJointName, NamesEveryJointOnceInSnakeCase) {
  std::set<std::string> names;
  for (std::size_t j = 0; j < kSahJointCount; ++j) {
    const std::string name(sah_joint_name(j));
    EXPECT_EQ(name.find_first_not_of("abcdefghijklmnopqrstuvwxyz_"), std::string::npos) << name;
    names.insert(name);
  }
  EXPECT_EQ(names.size(), kSahJointCount);
  EXPECT_EQ(sah_joint_name(kThumbBase), "thumb_base");
  EXPECT_EQ(sah_joint_name(kRingMedium), "ring_medium");
  EXPECT_EQ(sah_joint_name(kSahJointCount), "unknown");
}

TEST(SahJointRanges, AreNinetyDegreeFlexionsAndThirtyDegreeAbductions) {
  const auto ranges = sah_joint_ranges();
  constexpr double deg = std::numbers::pi / 180.0;
  for (std::size_t j : {kThumbAbduction, kIndexAbduction, kMiddleAbduction, kRingAbduction}) {
    EXPECT_NEAR(ranges[j].min, -15 * deg, 1e-12) << sah_joint_name(j);
    EXPECT_NEAR(ranges[j].max, 15 * deg, 1e-12) << sah_joint_name(j);
  }
  for (std::size_t j : {kThumbBase, kThumbProximal, kThumbMedium, kIndexProximal, kIndexMedium,
                        kMiddleProximal, kMiddleMedium, kRingProximal, kRingMedium}) {
    EXPECT_EQ(ranges[j].min, 0.0) << sah_joint_name(j);
    EXPECT_NEAR(ranges[j].max, 90 * deg, 1e-12) << sah_joint_name(j);
  }
}

TEST(SahJointRanges, FitTheCanCodecsJointRange) {
  for (const Range& r : sah_joint_ranges()) {
    EXPECT_LT(r.min, r.max);
    EXPECT_GE(r.min, -can::kJointLimitRad);
    EXPECT_LE(r.max, can::kJointLimitRad);
  }
}

}  // namespace
}  // namespace teleop::hand
