// Paper 1's joint-space mapping (Algorithms 1-4) as docs/mapping.md reads it.
// Expected values are computed by hand from the formulas in docs/mapping.md, not from the code under test.

#include "teleop/mapping/joint_space.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

namespace teleop::mapping {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kEps = 1e-12;
constexpr double kSentinel = 99.0;  // a value no mapping writes, to see which joints it owns

/// A config whose every channel is calibrated to [0, 100], so raw = 100 * normalised.
JointSpaceConfig percent_config() {
  JointSpaceConfig c;
  c.channel_ranges.assign(c.layout.channel_count, Range{0.0, 100.0});
  return c;
}

/// A raw 22-channel sample with every channel at `value`.
std::vector<double> raw_sample(double value) { return std::vector<double>(22, value); }

NormalisedGlove glove_at(double v) {
  NormalisedGlove g{};
  g.thumb_base = g.thumb_index_abduction = g.thumb_medium = g.thumb_distal = v;
  g.index_proximal = g.index_medium = g.index_distal = g.index_middle_abduction = v;
  g.middle_proximal = g.middle_medium = g.middle_distal = g.middle_ring_abduction = v;
  g.ring_proximal = g.ring_medium = g.ring_distal = v;
  return g;
}

SahJoints sentinel_joints() {
  SahJoints out{};
  out.fill(kSentinel);
  return out;
}

// --- Normalise and scale ------------------------------------------------------------------

TEST(Normalise, SaturatesBelowXMinToZero) {
  const Range cal{10.0, 110.0};
  EXPECT_EQ(normalise(10.0, cal), 0.0);
  EXPECT_EQ(normalise(9.0, cal), 0.0);
  EXPECT_EQ(normalise(-1000.0, cal), 0.0);
}

TEST(Normalise, SaturatesAboveXMaxToOne) {
  const Range cal{10.0, 110.0};
  EXPECT_EQ(normalise(110.0, cal), 1.0);
  EXPECT_EQ(normalise(111.0, cal), 1.0);
  EXPECT_EQ(normalise(1e6, cal), 1.0);
}

TEST(Normalise, IsLinearBetweenXMinAndXMax) {
  const Range cal{10.0, 110.0};
  EXPECT_NEAR(normalise(60.0, cal), 0.5, kEps);
  EXPECT_NEAR(normalise(35.0, cal), 0.25, kEps);
  EXPECT_NEAR(normalise(127.5, Range{0.0, 255.0}), 0.5, kEps);
}

TEST(Saturate, ClampsToTheUnitInterval) {
  EXPECT_EQ(saturate(-0.1), 0.0);
  EXPECT_EQ(saturate(0.3), 0.3);
  EXPECT_EQ(saturate(1.7), 1.0);
}

TEST(Scale, MapsZeroToYMinHalfToMidpointAndOneToYMax) {
  const Range joint{-0.2, 0.6};
  EXPECT_NEAR(scale(0.0, joint), -0.2, kEps);
  EXPECT_NEAR(scale(0.5, joint), 0.2, kEps);
  EXPECT_NEAR(scale(1.0, joint), 0.6, kEps);
}

// --- Algorithm 1: flexion -------------------------------------------------------------------

TEST(FlexionMapping, MapsProximalDirectlyAndMediumFromTheMeanOfMediumAndDistal) {
  JointSpaceConfig c;
  // A medium range with y_min != 0 tells scale((M + D) / 2) from scale(M + D) / 2.
  c.joint_ranges[kIndexMedium] = Range{0.1, 1.5};
  NormalisedGlove g = glove_at(0.0);
  g.index_proximal = 0.2;
  g.index_medium = 0.4;
  g.index_distal = 0.8;
  g.middle_proximal = 1.0;
  g.middle_medium = 0.0;
  g.middle_distal = 0.5;
  g.ring_proximal = 0.0;
  g.ring_medium = 1.0;
  g.ring_distal = 1.0;
  SahJoints out = sentinel_joints();

  flexion_mapping(g, c, out);

  EXPECT_NEAR(out[kIndexProximal], 18.0 * kDeg, kEps);
  EXPECT_NEAR(out[kIndexMedium], 0.1 + 0.6 * 1.4, kEps);
  EXPECT_NEAR(out[kMiddleProximal], 90.0 * kDeg, kEps);
  EXPECT_NEAR(out[kMiddleMedium], 22.5 * kDeg, kEps);
  EXPECT_NEAR(out[kRingProximal], 0.0, kEps);
  EXPECT_NEAR(out[kRingMedium], 90.0 * kDeg, kEps);
}

TEST(FlexionMapping, WritesOnlyTheFingerFlexionJoints) {
  SahJoints out = sentinel_joints();
  flexion_mapping(glove_at(0.5), JointSpaceConfig{}, out);
  for (std::size_t j : {kThumbBase, kThumbAbduction, kThumbProximal, kThumbMedium,
                        kIndexAbduction, kMiddleAbduction, kRingAbduction}) {
    EXPECT_EQ(out[j], kSentinel) << "joint " << j;
  }
  for (std::size_t j : {kIndexProximal, kIndexMedium, kMiddleProximal, kMiddleMedium,
                        kRingProximal, kRingMedium}) {
    EXPECT_NE(out[j], kSentinel) << "joint " << j;
  }
}

// --- Algorithm 2: abduction with the µ rule ------------------------------------------------
// Defaults: every abduction joint spans [-15°, 15°] (30°) and µ = 6°, so µ = 0.2 normalised.

struct Abduction {
  double index, middle, ring;  // rad
};

Abduction abduct(double theta1, double theta2, const JointSpaceConfig& c = {}) {
  NormalisedGlove g = glove_at(0.0);
  g.index_middle_abduction = theta1;
  g.middle_ring_abduction = theta2;
  SahJoints out = sentinel_joints();
  abduction_mapping(g, c, out);
  return {out[kIndexAbduction], out[kMiddleAbduction], out[kRingAbduction]};
}

TEST(AbductionMapping, LeavesWellSeparatedFingersAlone) {
  // θ1 = θ2 = 0.9: ω = (0.9, 0.5, 0.1), neither rule fires.
  const Abduction a = abduct(0.9, 0.9);
  EXPECT_NEAR(a.index, 12.0 * kDeg, kEps);
  EXPECT_NEAR(a.middle, 0.0, kEps);
  EXPECT_NEAR(a.ring, -12.0 * kDeg, kEps);
}

TEST(AbductionMapping, KeepsIndexAtLeastMuAwayFromMiddle) {
  // θ1 = 0.5, θ2 = 0.9: ω_m = 0.7, ω_i = 0.5 < 0.7 + 0.2 -> 0.9; ω_r = 0.1 stays.
  const Abduction a = abduct(0.5, 0.9);
  EXPECT_NEAR(a.index, 12.0 * kDeg, kEps);
  EXPECT_NEAR(a.middle, 6.0 * kDeg, kEps);
  EXPECT_NEAR(a.ring, -12.0 * kDeg, kEps);
}

TEST(AbductionMapping, KeepsRingAtLeastMuAwayFromMiddle) {
  // θ1 = 0.9, θ2 = 0.5: ω_m = 0.3, ω_i = 0.9 stays; ω_r = 0.5 > 0.3 - 0.2 -> 0.1.
  const Abduction a = abduct(0.9, 0.5);
  EXPECT_NEAR(a.index, 12.0 * kDeg, kEps);
  EXPECT_NEAR(a.middle, -6.0 * kDeg, kEps);
  EXPECT_NEAR(a.ring, -12.0 * kDeg, kEps);
}

TEST(AbductionMapping, AppliesBothRulesWhenBothNeighboursAreTooClose) {
  // θ1 = 0.3, θ2 = 0.5: ω_m = 0.6, ω_i -> 0.8, ω_r = 0.5 -> 0.4.
  const Abduction a = abduct(0.3, 0.5);
  EXPECT_NEAR(a.index, 9.0 * kDeg, kEps);
  EXPECT_NEAR(a.middle, 3.0 * kDeg, kEps);
  EXPECT_NEAR(a.ring, -3.0 * kDeg, kEps);
}

TEST(AbductionMapping, ClampsIndexToItsJointLimitAfterTheMuRule) {
  // θ1 = 0, θ2 = 1: ω_m = 1, ω_i -> 1.2, clamped to 1; ω_r = 0 stays.
  const Abduction a = abduct(0.0, 1.0);
  EXPECT_NEAR(a.index, 15.0 * kDeg, kEps);
  EXPECT_NEAR(a.middle, 15.0 * kDeg, kEps);
  EXPECT_NEAR(a.ring, -15.0 * kDeg, kEps);
}

TEST(AbductionMapping, ClampsRingToItsJointLimitAfterTheMuRule) {
  // θ1 = 1, θ2 = 0: ω_m = 0, ω_i = 1 stays; ω_r = 1 -> -0.2, clamped to 0.
  const Abduction a = abduct(1.0, 0.0);
  EXPECT_NEAR(a.index, 15.0 * kDeg, kEps);
  EXPECT_NEAR(a.middle, -15.0 * kDeg, kEps);
  EXPECT_NEAR(a.ring, -15.0 * kDeg, kEps);
}

TEST(AbductionMapping, AppliesMuInTheMiddleJointsNormalisedUnits) {
  // Middle spans 60°, so µ = 6° is 0.1 normalised: θ1 = 0.5, θ2 = 0.9 gives ω_m = 0.7 and
  // ω_i -> 0.8, which the index joint's own [-15°, 15°] range scales to 9°.
  JointSpaceConfig c;
  c.joint_ranges[kMiddleAbduction] = Range{-30.0 * kDeg, 30.0 * kDeg};
  const Abduction a = abduct(0.5, 0.9, c);
  EXPECT_NEAR(a.index, 9.0 * kDeg, kEps);
  EXPECT_NEAR(a.middle, 12.0 * kDeg, kEps);
  EXPECT_NEAR(a.ring, -12.0 * kDeg, kEps);
}

TEST(AbductionMapping, TakesMuFromTheConfigInDegrees) {
  // µ = 3° is 0.1 normalised: θ1 = 0.5, θ2 = 0.9 gives ω_i -> 0.8.
  JointSpaceConfig c;
  c.mu_deg = 3.0;
  EXPECT_NEAR(abduct(0.5, 0.9, c).index, 9.0 * kDeg, kEps);
}

TEST(AbductionMapping, WritesOnlyTheAbductionJoints) {
  SahJoints out = sentinel_joints();
  abduction_mapping(glove_at(0.5), JointSpaceConfig{}, out);
  for (std::size_t j = 0; j < kSahJointCount; ++j) {
    const bool owned = j == kIndexAbduction || j == kMiddleAbduction || j == kRingAbduction;
    EXPECT_EQ(out[j] != kSentinel, owned) << "joint " << j;
  }
}

// --- Algorithm 3: thumb flexion -------------------------------------------------------------

TEST(ThumbFlexionMapping, TakesThumbProximalFromTheThumbIndexAbductionSensor) {
  JointSpaceConfig c;
  c.joint_ranges[kThumbMedium] = Range{0.2, 1.2};
  NormalisedGlove g = glove_at(0.9);  // every other sensor elsewhere, so a wrong pick shows
  g.thumb_index_abduction = 0.4;
  g.thumb_medium = 0.1;
  g.thumb_distal = 0.5;
  SahJoints out = sentinel_joints();

  thumb_flexion_mapping(g, c, out);

  EXPECT_NEAR(out[kThumbProximal], 36.0 * kDeg, kEps);
  EXPECT_NEAR(out[kThumbMedium], 0.2 + 0.3 * 1.0, kEps);
  for (std::size_t j = 0; j < kSahJointCount; ++j) {
    if (j != kThumbProximal && j != kThumbMedium) {
      EXPECT_EQ(out[j], kSentinel) << "joint " << j;
    }
  }
}

TEST(ThumbFlexionMapping, ReadsGloveChannelThreeForThumbProximal) {
  const JointSpaceConfig c = percent_config();
  std::vector<double> raw = raw_sample(90.0);
  raw[3] = 40.0;  // S_A^TI (Fig. 3 id d)
  const auto q = joint_space_mapping(raw, c);
  ASSERT_TRUE(q.has_value());
  EXPECT_NEAR((*q)[kThumbProximal], 36.0 * kDeg, kEps);
}

// --- Algorithm 4: thumb base and abduction ----------------------------------------------------

struct Thumb {
  double base, abduction;  // rad
};

Thumb thumb(double t, const JointSpaceConfig& c) {
  NormalisedGlove g = glove_at(0.0);
  g.thumb_base = t;
  SahJoints out = sentinel_joints();
  thumb_base_abduction_mapping(g, c, out);
  for (std::size_t j = 0; j < kSahJointCount; ++j) {
    if (j != kThumbBase && j != kThumbAbduction) {
      EXPECT_EQ(out[j], kSentinel) << "joint " << j;
    }
  }
  return {out[kThumbBase], out[kThumbAbduction]};
}

JointSpaceConfig thumb_config() {
  JointSpaceConfig c;
  c.joint_ranges[kThumbBase] = Range{0.1, 1.6};  // y_min != 0, so y_min and 0 differ
  return c;
}

TEST(ThumbBaseAbductionMapping, HoldsThumbBaseAtYMinBelowOneHalf) {
  const Thumb a = thumb(0.3, thumb_config());
  EXPECT_NEAR(a.base, 0.1, kEps);
  EXPECT_NEAR(a.abduction, -6.0 * kDeg, kEps);
  EXPECT_NEAR(thumb(0.0, thumb_config()).base, 0.1, kEps);
  EXPECT_NEAR(thumb(0.4999, thumb_config()).base, 0.1, kEps);
}

TEST(ThumbBaseAbductionMapping, ScalesTheUpperHalfOfTheRollOntoTheWholeThumbBaseRange) {
  const Thumb a = thumb(0.75, thumb_config());
  EXPECT_NEAR(a.base, 0.1 + 0.5 * 1.5, kEps);
  EXPECT_NEAR(a.abduction, 7.5 * kDeg, kEps);
  EXPECT_NEAR(thumb(1.0, thumb_config()).base, 1.6, kEps);
}

TEST(ThumbBaseAbductionMapping, IsContinuousAtOneHalf) {
  EXPECT_NEAR(thumb(0.5, thumb_config()).base, 0.1, kEps);
  EXPECT_NEAR(thumb(0.5, thumb_config()).abduction, 0.0, kEps);
}

TEST(ThumbBaseAbductionMapping, ScalesThumbAbductionFromTheWholeRoll) {
  EXPECT_NEAR(thumb(0.0, thumb_config()).abduction, -15.0 * kDeg, kEps);
  EXPECT_NEAR(thumb(1.0, thumb_config()).abduction, 15.0 * kDeg, kEps);
}

// --- The whole mapping ------------------------------------------------------------------------

TEST(JointSpaceMapping, MapsAHandComputedSampleToEveryJoint) {
  const JointSpaceConfig c = percent_config();
  std::vector<double> raw = raw_sample(0.0);
  raw[2] = 80.0;   // T = 0.8
  raw[3] = 30.0;   // S_A^TI
  raw[4] = 20.0;   // S_M^T
  raw[5] = 60.0;   // S_D^T
  raw[6] = 10.0;   // S_P^I
  raw[7] = 50.0;   // S_M^I
  raw[8] = 70.0;   // S_D^I
  raw[9] = 90.0;   // θ1
  raw[10] = 40.0;  // S_P^M
  raw[11] = 0.0;   // S_M^M
  raw[12] = 100.0; // S_D^M
  raw[13] = 90.0;  // θ2
  raw[14] = 150.0; // S_P^R, saturates to 1
  raw[15] = -20.0; // S_M^R, saturates to 0
  raw[16] = 50.0;  // S_D^R

  const auto q = joint_space_mapping(raw, c);

  ASSERT_TRUE(q.has_value());
  const SahJoints& j = *q;
  EXPECT_NEAR(j[kThumbBase], 54.0 * kDeg, kEps);        // scale(0.6)
  EXPECT_NEAR(j[kThumbAbduction], 9.0 * kDeg, kEps);    // scale(0.8)
  EXPECT_NEAR(j[kThumbProximal], 27.0 * kDeg, kEps);    // scale(0.3)
  EXPECT_NEAR(j[kThumbMedium], 36.0 * kDeg, kEps);      // scale(0.4)
  EXPECT_NEAR(j[kIndexAbduction], 12.0 * kDeg, kEps);   // ω_i = 0.9
  EXPECT_NEAR(j[kIndexProximal], 9.0 * kDeg, kEps);     // scale(0.1)
  EXPECT_NEAR(j[kIndexMedium], 54.0 * kDeg, kEps);      // scale(0.6)
  EXPECT_NEAR(j[kMiddleAbduction], 0.0, kEps);          // ω_m = 0.5
  EXPECT_NEAR(j[kMiddleProximal], 36.0 * kDeg, kEps);   // scale(0.4)
  EXPECT_NEAR(j[kMiddleMedium], 45.0 * kDeg, kEps);     // scale(0.5)
  EXPECT_NEAR(j[kRingAbduction], -12.0 * kDeg, kEps);   // ω_r = 0.1
  EXPECT_NEAR(j[kRingProximal], 90.0 * kDeg, kEps);     // scale(1)
  EXPECT_NEAR(j[kRingMedium], 22.5 * kDeg, kEps);       // scale(0.25)
}

TEST(JointSpaceMapping, UsesEachChannelsOwnCalibration) {
  JointSpaceConfig c = percent_config();
  c.channel_ranges[6] = Range{100.0, 200.0};  // S_P^I
  std::vector<double> raw = raw_sample(0.0);
  raw[6] = 150.0;
  const auto q = joint_space_mapping(raw, c);
  ASSERT_TRUE(q.has_value());
  EXPECT_NEAR((*q)[kIndexProximal], 45.0 * kDeg, kEps);
}

TEST(JointSpaceMapping, FollowsTheConfiguredChannelLayout) {
  JointSpaceConfig c = percent_config();
  c.layout.index_proximal = 21;  // another glove puts S_P^I on the last channel
  std::vector<double> raw = raw_sample(0.0);
  raw[21] = 50.0;
  const auto q = joint_space_mapping(raw, c);
  ASSERT_TRUE(q.has_value());
  EXPECT_NEAR((*q)[kIndexProximal], 45.0 * kDeg, kEps);
}

TEST(JointSpaceMapping, RejectsTooFewChannels) {
  EXPECT_FALSE(joint_space_mapping(std::vector<double>(21, 100.0), JointSpaceConfig{}));
}

TEST(JointSpaceMapping, RejectsTooManyChannels) {
  EXPECT_FALSE(joint_space_mapping(std::vector<double>(23, 100.0), JointSpaceConfig{}));
  EXPECT_FALSE(joint_space_mapping(std::vector<double>{}, JointSpaceConfig{}));
}

TEST(JointSpaceMapping, RejectsACalibrationWithAnotherChannelCount) {
  JointSpaceConfig c;
  c.channel_ranges.resize(21);
  EXPECT_FALSE(joint_space_mapping(raw_sample(100.0), c));
}

TEST(JointSpaceMapping, RejectsNaNInEveryChannelItReads) {
  const JointSpaceConfig c;
  for (std::size_t channel : c.layout.channels()) {
    std::vector<double> raw = raw_sample(100.0);
    raw[channel] = std::numeric_limits<double>::quiet_NaN();
    EXPECT_FALSE(joint_space_mapping(raw, c)) << "NaN in channel " << channel;
  }
}

TEST(JointSpaceMapping, RejectsInfinityInAChannelItReads) {
  std::vector<double> raw = raw_sample(100.0);
  raw[9] = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(joint_space_mapping(raw, JointSpaceConfig{}));
  raw[9] = -std::numeric_limits<double>::infinity();
  EXPECT_FALSE(joint_space_mapping(raw, JointSpaceConfig{}));
}

TEST(JointSpaceMapping, IgnoresNaNInTheUnreadWristChannel) {
  std::vector<double> raw = raw_sample(100.0);
  raw[21] = std::numeric_limits<double>::quiet_NaN();
  const auto with_nan = joint_space_mapping(raw, JointSpaceConfig{});
  ASSERT_TRUE(with_nan.has_value());
  EXPECT_EQ(*with_nan, *joint_space_mapping(raw_sample(100.0), JointSpaceConfig{}));
}

TEST(JointSpaceMapping, IgnoresNaNInEveryUnreadChannel) {
  std::vector<double> raw = raw_sample(100.0);
  constexpr std::array<std::size_t, 7> kUnread{0, 1, 17, 18, 19, 20, 21};
  for (std::size_t channel : kUnread) raw[channel] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(joint_space_mapping(raw, JointSpaceConfig{}).has_value());
}

// --- Seeded properties --------------------------------------------------------------------

TEST(NormaliseGlove, AnAbsentDistalSensorReadsAsItsFingersMediumSensor) {
  // The 18-sensor CyberGlove has no DIP sensors; its model says so (docs/cyberglove.md),
  // and whatever the sample holds in those channels is not read.
  const JointSpaceConfig c = percent_config();
  std::vector<double> raw = raw_sample(10.0);
  raw[c.layout.index_medium] = 40.0;
  raw[c.layout.index_distal] = std::numeric_limits<double>::quiet_NaN();
  raw[c.layout.middle_medium] = 70.0;
  raw[c.layout.middle_distal] = 99.0;
  raw[c.layout.ring_distal] = 25.0;  // present: read as itself
  AbsentChannels absent;
  absent.set(c.layout.index_distal);
  absent.set(c.layout.middle_distal);
  const std::optional<NormalisedGlove> g = normalise_glove(raw, c, absent);
  ASSERT_TRUE(g.has_value());
  EXPECT_NEAR(g->index_distal, 0.40, kEps);
  EXPECT_NEAR(g->middle_distal, 0.70, kEps);
  EXPECT_NEAR(g->ring_distal, 0.25, kEps);
  EXPECT_NEAR(g->thumb_distal, 0.10, kEps);
  // Medium flexion = scale((M + D) / 2): with D absent it is scale(M).
  const std::optional<SahJoints> j = joint_space_mapping(raw, c, absent);
  ASSERT_TRUE(j.has_value());
  const Range r = c.joint_ranges[kIndexMedium];
  EXPECT_NEAR((*j)[kIndexMedium], r.min + 0.40 * (r.max - r.min), kEps);
}

TEST(NormaliseGlove, MinusOneIsACountBelowTheRangeLikeAnyOtherNeverAnAbsentSensor) {
  // Once -1 in a distal channel meant "no such sensor", and a 22-sensor sample holding it
  // (a replay, a bad calibration) doubled the medium sensor's weight.
  const JointSpaceConfig c = percent_config();
  std::vector<double> raw = raw_sample(50.0);
  raw[c.layout.index_medium] = -1.0;
  raw[c.layout.index_distal] = -1.0;
  raw[c.layout.middle_medium] = 80.0;
  raw[c.layout.middle_distal] = -1.0;
  raw[c.layout.ring_distal] = -3.0;
  const std::optional<NormalisedGlove> g = normalise_glove(raw, c);
  ASSERT_TRUE(g.has_value());
  EXPECT_EQ(g->index_medium, 0.0);
  EXPECT_EQ(g->index_distal, 0.0);
  EXPECT_EQ(g->middle_distal, 0.0) << "read as the medium sensor (0.8): an in-band marker";
  EXPECT_EQ(g->ring_distal, 0.0);
  const std::optional<SahJoints> j = joint_space_mapping(raw, c);
  ASSERT_TRUE(j.has_value());
  const Range r = c.joint_ranges[kMiddleMedium];
  EXPECT_NEAR((*j)[kMiddleMedium], r.min + 0.40 * (r.max - r.min), kEps);
}

TEST(NormaliseGlove, AnAbsentChannelTheMappingNeedsOtherThanADistalOneRefusesTheSample) {
  const JointSpaceConfig c = percent_config();
  const std::vector<double> raw = raw_sample(50.0);
  AbsentChannels absent;
  absent.set(c.layout.index_medium);
  EXPECT_FALSE(normalise_glove(raw, c, absent).has_value());
  AbsentChannels unread;
  unread.set(0);  // the palm arch: not read by the mapping
  EXPECT_TRUE(normalise_glove(raw, c, unread).has_value());
}

TEST(JointSpaceMapping, KeepsEveryJointWithinItsRangeForRandomRawSamples) {
  int seed{42};
  std::mt19937 gen(static_cast<std::mt19937::result_type>(seed));
  std::uniform_real_distribution<double> dist(-50.0, 300.0);
  const JointSpaceConfig c;
  std::vector<double> raw(22);
  for (int n = 0; n < 10000; ++n) {
    for (double& v : raw) v = dist(gen);
    const auto q = joint_space_mapping(raw, c);
    ASSERT_TRUE(q.has_value()) << "sample " << n;
    for (std::size_t j = 0; j < kSahJointCount; ++j) {
      const Range& r = c.joint_ranges[j];
      ASSERT_TRUE((*q)[j] >= r.min && (*q)[j] <= r.max)
          << "sample " << n << ", joint " << j << " = " << (*q)[j] << " rad outside [" << r.min
          << ", " << r.max << "]";
    }
  }
}

TEST(AbductionMapping, SeparatesNeighboursByMuUnlessAJointLimitIntervenes) {
  int seed{42};
  std::mt19937 gen(static_cast<std::mt19937::result_type>(seed));
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const JointSpaceConfig c;
  const Range& r = c.joint_ranges[kMiddleAbduction];
  const double mu = c.mu_deg * kDeg;  // index, middle and ring share one range by default
  for (int n = 0; n < 10000; ++n) {
    const Abduction a = abduct(unit(gen), unit(gen), c);
    if (a.middle + mu <= r.max) {
      ASSERT_GE(a.index - a.middle, mu - 1e-9) << "sample " << n;
    }
    if (a.middle - mu >= r.min) {
      ASSERT_GE(a.middle - a.ring, mu - 1e-9) << "sample " << n;
    }
  }
}

}  // namespace
}  // namespace teleop::mapping
