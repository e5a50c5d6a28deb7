// HybridMapping: the paper's stateless switch, latching with hysteresis, the blend and the
// rate limit, and the joint and fuzzy kinds.

#include "teleop/mapping/hybrid.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <random>
#include <vector>

namespace teleop::mapping {
namespace {

constexpr std::int64_t kMs = 1'000'000;  // ns
constexpr double kEps = 1e-12;

/// A raw sample (default calibration 0..255) whose normalised values are `g`.
std::vector<double> raw_of(const NormalisedGlove& g) {
  const GloveLayout l;
  std::vector<double> raw(l.channel_count, 0.0);
  const auto set = [&](std::size_t channel, double n) { raw[channel] = 255.0 * n; };
  set(l.thumb_base, g.thumb_base);
  set(l.thumb_index_abduction, g.thumb_index_abduction);
  set(l.thumb_medium, g.thumb_medium);
  set(l.thumb_distal, g.thumb_distal);
  set(l.index_proximal, g.index_proximal);
  set(l.index_medium, g.index_medium);
  set(l.index_distal, g.index_distal);
  set(l.index_middle_abduction, g.index_middle_abduction);
  set(l.middle_proximal, g.middle_proximal);
  set(l.middle_medium, g.middle_medium);
  set(l.middle_distal, g.middle_distal);
  set(l.middle_ring_abduction, g.middle_ring_abduction);
  set(l.ring_proximal, g.ring_proximal);
  set(l.ring_medium, g.ring_medium);
  set(l.ring_distal, g.ring_distal);
  return raw;
}

/// The operator's TIe: thumb rolled (V_R^T in B), thumb and index extended (A), middle and
/// ring curled (C). `index_proximal` is Algorithm 5's k; `index_flex` sets V_F^I = 0.9 x.
NormalisedGlove tie_posture(double index_proximal = 0.3, double index_flex = 0.1) {
  NormalisedGlove g{};
  g.thumb_base = 0.6;
  g.thumb_index_abduction = 0.2;
  g.thumb_medium = g.thumb_distal = 0.1;
  g.index_proximal = index_proximal;
  g.index_medium = g.index_distal = index_flex;
  g.index_middle_abduction = g.middle_ring_abduction = 0.5;
  g.middle_proximal = g.ring_proximal = 0.95;
  g.middle_medium = g.middle_distal = g.ring_medium = g.ring_distal = 0.9;
  return g;
}

/// Free motion: the thumb is not rolled across the palm (V_R^T = 0.1, in A), so no rule fires.
NormalisedGlove free_posture(double flex = 0.4) {
  NormalisedGlove g = tie_posture();
  g.thumb_base = 0.1;
  g.index_proximal = g.middle_proximal = g.ring_proximal = flex;
  return g;
}

HybridMapping make(MappingKind kind, const HybridConfig& h = {}) {
  return HybridMapping(kind, JointSpaceConfig{}, FuzzyConfig{}, PoseConfig{}, h);
}

TEST(HybridMapping, JointKindIsAlgorithms1To4AndComputesNoAlpha) {
  HybridMapping m = make(MappingKind::kJoint);
  const auto raw = raw_of(tie_posture());
  const auto r = m.step(raw, 0);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->mode, OutputMode::kJoint);
  EXPECT_EQ(r->gt, GraspType::kNone);
  EXPECT_EQ(r->joints, *joint_space_mapping(raw, JointSpaceConfig{}));
  for (double a : r->alpha) EXPECT_EQ(a, 0.0);
}

TEST(HybridMapping, StatelessUsesThePoseOfARecognisedGrasp) {
  HybridMapping m = make(MappingKind::kHybrid);
  const auto r = m.step(raw_of(tie_posture(0.3)), 0);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->mode, OutputMode::kPose);
  EXPECT_EQ(r->gt, GraspType::kTIe);
  EXPECT_EQ(r->recognised, GraspType::kTIe);
  EXPECT_NEAR(r->progress, 0.3, kEps);
  EXPECT_EQ(r->alpha[alpha_index(GraspType::kTIe)], 1.0);
  const SahJoints expected = pose_mapping(GraspType::kTIe, 0.3, PoseConfig{});
  for (std::size_t j = 0; j < kSahJointCount; ++j) EXPECT_NEAR(r->joints[j], expected[j], kEps);
}

TEST(HybridMapping, StatelessFallsBackToJointSpaceWhenNoGraspIsRecognised) {
  HybridMapping m = make(MappingKind::kHybrid);
  ASSERT_TRUE(m.step(raw_of(tie_posture()), 0));
  const auto raw = raw_of(free_posture());
  const auto r = m.step(raw, 10 * kMs);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->mode, OutputMode::kJoint);
  EXPECT_EQ(r->gt, GraspType::kNone);
  EXPECT_EQ(r->progress, 0.0);
  EXPECT_EQ(r->joints, *joint_space_mapping(raw, JointSpaceConfig{}));  // the paper's jump
}

TEST(HybridMapping, RefusesWhatJointSpaceMappingRefusesAndKeepsItsState) {
  HybridConfig h;
  h.mode = SwitchMode::kLatched;
  h.enter_samples = 2;
  HybridMapping m = make(MappingKind::kHybrid, h);
  ASSERT_EQ(m.step(raw_of(tie_posture()), 0)->mode, OutputMode::kJoint);  // 1 of 2
  std::vector<double> bad = raw_of(tie_posture());
  bad[GloveLayout{}.index_proximal] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(m.step(bad, 10 * kMs).has_value());
  EXPECT_FALSE(m.step(std::vector<double>(21, 100.0), 20 * kMs).has_value());
  EXPECT_EQ(m.step(raw_of(tie_posture()), 30 * kMs)->mode, OutputMode::kPose);  // 2 of 2
}

TEST(HybridMapping, FuzzyKindStartsAtTheRestPoseAndHoldsTheLastPoseWhenNoGraspIsSeen) {
  HybridMapping m = make(MappingKind::kFuzzy);
  const auto first = m.step(raw_of(free_posture()), 0);
  ASSERT_TRUE(first.has_value());
  EXPECT_EQ(first->mode, OutputMode::kPose);
  EXPECT_EQ(first->gt, GraspType::kNone);
  const auto ranges = JointSpaceConfig::default_sah_joint_ranges();
  for (std::size_t j = 0; j < kSahJointCount; ++j) {
    EXPECT_EQ(first->joints[j], std::clamp(0.0, ranges[j].min, ranges[j].max));
  }
  const auto grasp = m.step(raw_of(tie_posture(0.6)), 10 * kMs);
  ASSERT_TRUE(grasp.has_value());
  EXPECT_EQ(grasp->gt, GraspType::kTIe);
  const auto held = m.step(raw_of(free_posture(0.9)), 20 * kMs);
  ASSERT_TRUE(held.has_value());
  EXPECT_EQ(held->mode, OutputMode::kPose);
  EXPECT_EQ(held->recognised, GraspType::kNone);
  EXPECT_EQ(held->gt, GraspType::kTIe);
  EXPECT_EQ(held->joints, grasp->joints);
  EXPECT_EQ(held->progress, grasp->progress);
}

TEST(HybridMapping, ThreeKindsGiveThreeDifferentOutputsDuringFreeMotion) {
  HybridMapping joint = make(MappingKind::kJoint);
  HybridMapping fuzzy = make(MappingKind::kFuzzy);
  HybridMapping hybrid = make(MappingKind::kHybrid);
  const auto tie = raw_of(tie_posture());
  const auto free = raw_of(free_posture());
  for (HybridMapping* m : {&joint, &fuzzy, &hybrid}) ASSERT_TRUE(m->step(tie, 0));
  const auto j = joint.step(free, kMs);
  const auto f = fuzzy.step(free, kMs);
  const auto h = hybrid.step(free, kMs);
  EXPECT_EQ(j->joints, h->joints);  // free motion: hybrid is joint-space
  EXPECT_NE(f->joints, h->joints);  // fuzzy holds the TIe pose
  EXPECT_EQ(j->mode, OutputMode::kJoint);
  EXPECT_EQ(f->mode, OutputMode::kPose);
  const auto jt = joint.step(tie, 2 * kMs);
  const auto ht = hybrid.step(tie, 2 * kMs);
  EXPECT_NE(jt->joints, ht->joints);  // in a grasp: hybrid is the pose
}

// --- Latching ---------------------------------------------------------------------------------

HybridConfig latched(int enter_samples = 3) {
  HybridConfig h;
  h.mode = SwitchMode::kLatched;
  h.tau_enter = 0.5;
  h.tau_exit = 0.3;
  h.enter_samples = enter_samples;
  h.k_release = 0.1;
  return h;
}

double tie_alpha(const NormalisedGlove& g) {
  return recognise(g, FuzzyConfig{}).alpha[alpha_index(GraspType::kTIe)];
}

TEST(LatchedHybrid, EntersAGraspOnlyAfterEnterSamplesConsecutiveSamples) {
  HybridMapping m = make(MappingKind::kHybrid, latched(3));
  const auto tie = raw_of(tie_posture());
  EXPECT_EQ(m.step(tie, 0)->mode, OutputMode::kJoint);
  EXPECT_EQ(m.step(tie, 1 * kMs)->mode, OutputMode::kJoint);
  EXPECT_EQ(m.step(raw_of(free_posture()), 2 * kMs)->mode, OutputMode::kJoint);  // count reset
  EXPECT_EQ(m.step(tie, 3 * kMs)->mode, OutputMode::kJoint);
  EXPECT_EQ(m.step(tie, 4 * kMs)->mode, OutputMode::kJoint);
  const auto r = m.step(tie, 5 * kMs);
  EXPECT_EQ(r->mode, OutputMode::kPose);
  EXPECT_EQ(r->gt, GraspType::kTIe);
}

TEST(LatchedHybrid, HoldsTheGraspWhileAlphaStaysAboveTauExit) {
  // V_F^I = 0.9 x; x = 0.3243 puts it where A is about 0.4: between tau_exit and tau_enter.
  const NormalisedGlove weak = tie_posture(0.3, 0.3243);
  const double a = tie_alpha(weak);
  ASSERT_GT(a, 0.3);
  ASSERT_LT(a, 0.5);
  HybridMapping stateless = make(MappingKind::kHybrid);
  EXPECT_EQ(stateless.step(raw_of(weak), 0)->mode, OutputMode::kJoint);  // below tau: out

  HybridMapping m = make(MappingKind::kHybrid, latched(1));
  ASSERT_EQ(m.step(raw_of(tie_posture()), 0)->mode, OutputMode::kPose);
  const auto r = m.step(raw_of(weak), kMs);
  EXPECT_EQ(r->mode, OutputMode::kPose);
  EXPECT_EQ(r->gt, GraspType::kTIe);
  EXPECT_EQ(r->recognised, GraspType::kNone);
}

TEST(LatchedHybrid, NeverEntersOnAlphaBetweenTauExitAndTauEnter) {
  HybridMapping m = make(MappingKind::kHybrid, latched(1));
  const auto weak = raw_of(tie_posture(0.3, 0.3243));
  for (int n = 0; n < 10; ++n) EXPECT_EQ(m.step(weak, n * kMs)->mode, OutputMode::kJoint);
}

TEST(LatchedHybrid, LeavesWhenAlphaDropsBelowTauExit) {
  const NormalisedGlove gone = tie_posture(0.3, 0.36);  // V_F^I = 0.324: A = 0.08
  ASSERT_LT(tie_alpha(gone), 0.3);
  HybridMapping m = make(MappingKind::kHybrid, latched(1));
  ASSERT_EQ(m.step(raw_of(tie_posture()), 0)->mode, OutputMode::kPose);
  const auto raw = raw_of(gone);
  const auto r = m.step(raw, kMs);
  EXPECT_EQ(r->mode, OutputMode::kJoint);
  EXPECT_EQ(r->joints, *joint_space_mapping(raw, JointSpaceConfig{}));
}

TEST(LatchedHybrid, IsReleasedByOpeningTheHand) {
  const NormalisedGlove open = tie_posture(0.05);  // k = 0.05 < k_release, still a TIe
  ASSERT_EQ(tie_alpha(open), 1.0);
  HybridMapping m = make(MappingKind::kHybrid, latched(1));
  ASSERT_EQ(m.step(raw_of(tie_posture(0.5)), 0)->mode, OutputMode::kPose);
  EXPECT_EQ(m.step(raw_of(open), kMs)->mode, OutputMode::kJoint);
  EXPECT_EQ(m.step(raw_of(open), 2 * kMs)->mode, OutputMode::kJoint);  // and stays out
  EXPECT_EQ(m.step(raw_of(tie_posture(0.5)), 3 * kMs)->mode, OutputMode::kPose);
}

TEST(LatchedHybrid, KeepsTheLatchedGraspWhenAnotherBecomesMoreLikely) {
  // From TIe to TIf: thumb and index flex into B while middle and ring stay curled.
  NormalisedGlove tif = tie_posture(0.5);
  tif.thumb_medium = tif.thumb_distal = 0.55;
  tif.index_medium = tif.index_distal = 0.5;
  ASSERT_EQ(recognise(tif, FuzzyConfig{}).gt, GraspType::kTIf);
  HybridConfig h = latched(1);
  h.tau_exit = 0.0;  // only opening the hand releases
  HybridMapping m = make(MappingKind::kHybrid, h);
  ASSERT_EQ(m.step(raw_of(tie_posture(0.5)), 0)->gt, GraspType::kTIe);
  const auto r = m.step(raw_of(tif), kMs);
  EXPECT_EQ(r->gt, GraspType::kTIe);
  EXPECT_EQ(r->recognised, GraspType::kTIf);
  HybridMapping stateless = make(MappingKind::kHybrid);
  EXPECT_EQ(stateless.step(raw_of(tif), 0)->gt, GraspType::kTIf);
}

// --- Blend and rate limit ----------------------------------------------------------------------

TEST(HybridBlend, StartsAtThePreviousOutputAndReachesTheNewMappingAfterBlendS) {
  HybridConfig h;
  h.blend_s = 0.1;
  HybridMapping m = make(MappingKind::kHybrid, h);
  const auto free_raw = raw_of(free_posture());
  const auto before = m.step(free_raw, 0);
  ASSERT_EQ(before->mode, OutputMode::kJoint);
  const auto tie = raw_of(tie_posture(0.3));
  const SahJoints target = pose_mapping(GraspType::kTIe, 0.3, PoseConfig{});
  const auto at_switch = m.step(tie, 10 * kMs);
  EXPECT_EQ(at_switch->mode, OutputMode::kPose);
  EXPECT_EQ(at_switch->joints, before->joints);
  const auto halfway = m.step(tie, 60 * kMs);
  for (std::size_t j = 0; j < kSahJointCount; ++j) {
    EXPECT_NEAR(halfway->joints[j], 0.5 * (before->joints[j] + target[j]), 1e-9) << j;
  }
  const auto done = m.step(tie, 110 * kMs);
  for (std::size_t j = 0; j < kSahJointCount; ++j) EXPECT_NEAR(done->joints[j], target[j], kEps);
}

TEST(HybridRateLimit, BoundsEveryJointStepByMaxSpeedTimesDt) {
  HybridConfig h;
  h.max_joint_speed_rad_s = 2.0;
  HybridMapping m = make(MappingKind::kHybrid, h);
  const auto first = m.step(raw_of(free_posture(0.0)), 0);
  const auto next = m.step(raw_of(free_posture(1.0)), 10 * kMs);  // wants +90 deg at once
  EXPECT_NEAR(next->joints[kIndexProximal] - first->joints[kIndexProximal], 0.02, 1e-12);
}

// Stamps come from files and the network: the rate limit and the blend take the time between
// any two int64 stamps without overflowing (found by tests/fuzz/map_glove_csv_fuzz).
TEST(HybridRateLimit, TreatsTheWholeInt64StampRangeAsElapsedTime) {
  HybridConfig h;
  h.max_joint_speed_rad_s = 2.0;
  HybridMapping m = make(MappingKind::kHybrid, h);
  const auto first = m.step(raw_of(free_posture(0.0)), std::numeric_limits<std::int64_t>::min());
  const auto next = m.step(raw_of(free_posture(1.0)), std::numeric_limits<std::int64_t>::max());
  const auto unlimited = make(MappingKind::kHybrid).step(raw_of(free_posture(1.0)), 0);
  EXPECT_NE(first->joints, unlimited->joints);
  EXPECT_EQ(next->joints, unlimited->joints);  // 584 years passed: the limit does not bind
}

TEST(HybridBlend, TreatsTheWholeInt64StampRangeAsElapsedTime) {
  HybridConfig h;
  h.blend_s = 0.1;
  HybridMapping m = make(MappingKind::kHybrid, h);
  (void)m.step(raw_of(free_posture()), 0);
  (void)m.step(raw_of(tie_posture(0.3)), std::numeric_limits<std::int64_t>::min());  // blend starts
  const auto done = m.step(raw_of(tie_posture(0.3)), std::numeric_limits<std::int64_t>::max());
  const SahJoints target = pose_mapping(GraspType::kTIe, 0.3, PoseConfig{});
  for (std::size_t j = 0; j < kSahJointCount; ++j) EXPECT_NEAR(done->joints[j], target[j], kEps);
}

struct Scenario {
  const char* name;
  MappingKind kind;
  SwitchMode mode;
  double blend_s;
  double max_speed;
};

class HybridProperty : public ::testing::TestWithParam<Scenario> {};

/// A seeded random session: grasp postures, free motion, random raw samples and jitter.
std::vector<double> random_raw(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::uniform_int_distribution<int> pick(0, 2);
  const int kind = pick(rng);
  if (kind == 0) return raw_of(tie_posture(u(rng), 0.2 * u(rng)));
  if (kind == 1) return raw_of(free_posture(u(rng)));
  std::vector<double> raw(22);
  for (double& v : raw) v = 300.0 * u(rng) - 20.0;  // beyond the calibration too
  return raw;
}

TEST_P(HybridProperty, KeepsJointsInRangeAlphaInTheUnitIntervalAndStepsWithinTheRateLimit) {
  const Scenario& s = GetParam();
  int seed{42};
  std::mt19937 rng(static_cast<unsigned>(seed));
  std::uniform_int_distribution<std::int64_t> dt_ns(1 * kMs, 30 * kMs);
  HybridConfig h;
  h.mode = s.mode;
  h.blend_s = s.blend_s;
  h.max_joint_speed_rad_s = s.max_speed;
  h.enter_samples = 2;
  HybridMapping m = make(s.kind, h);
  const auto ranges = JointSpaceConfig::default_sah_joint_ranges();
  std::int64_t t = 0;
  std::optional<SahJoints> last;
  int switches = 0;
  OutputMode last_mode = OutputMode::kJoint;
  for (int n = 0; n < 5000; ++n) {
    const std::int64_t dt = dt_ns(rng);
    t += dt;
    const auto r = m.step(random_raw(rng), t);
    ASSERT_TRUE(r.has_value());
    for (std::size_t j = 0; j < kSahJointCount; ++j) {
      ASSERT_GE(r->joints[j], ranges[j].min) << "sample " << n << " joint " << j;
      ASSERT_LE(r->joints[j], ranges[j].max) << "sample " << n << " joint " << j;
      if (last && s.max_speed > 0.0) {
        ASSERT_LE(std::abs(r->joints[j] - (*last)[j]), s.max_speed * double(dt) * 1e-9 + 1e-12)
            << "sample " << n << " joint " << j;
      }
    }
    for (double a : r->alpha) ASSERT_TRUE(a >= 0.0 && a <= 1.0) << a;
    ASSERT_TRUE(r->progress >= 0.0 && r->progress <= 1.0) << r->progress;
    if (n > 0 && r->mode != last_mode) ++switches;
    last_mode = r->mode;
    last = r->joints;
  }
  if (s.kind == MappingKind::kHybrid) {
    EXPECT_GT(switches, 10) << "the session never switched";
  }
}

INSTANTIATE_TEST_SUITE_P(
    Sessions, HybridProperty,
    ::testing::Values(
        Scenario{"Joint", MappingKind::kJoint, SwitchMode::kStateless, 0.0, 0.0},
        Scenario{"Fuzzy", MappingKind::kFuzzy, SwitchMode::kStateless, 0.0, 0.0},
        Scenario{"Stateless", MappingKind::kHybrid, SwitchMode::kStateless, 0.0, 0.0},
        Scenario{"Latched", MappingKind::kHybrid, SwitchMode::kLatched, 0.0, 0.0},
        Scenario{"StatelessBlended", MappingKind::kHybrid, SwitchMode::kStateless, 0.2, 3.0},
        Scenario{"LatchedBlended", MappingKind::kHybrid, SwitchMode::kLatched, 0.2, 3.0},
        Scenario{"FuzzyRateLimited", MappingKind::kFuzzy, SwitchMode::kStateless, 0.0, 1.0},
        Scenario{"JointRateLimited", MappingKind::kJoint, SwitchMode::kStateless, 0.0, 5.0}),
    [](const ::testing::TestParamInfo<Scenario>& param_info) {
      return std::string(param_info.param.name);
    });

TEST(HybridMapping, ResetForgetsTheHistory) {
  HybridConfig h;
  h.max_joint_speed_rad_s = 0.1;
  HybridMapping m = make(MappingKind::kHybrid, h);
  ASSERT_TRUE(m.step(raw_of(free_posture(0.0)), 0));
  m.reset();
  const auto raw = raw_of(free_posture(1.0));
  EXPECT_EQ(m.step(raw, kMs)->joints, *joint_space_mapping(raw, JointSpaceConfig{}));
}

TEST(MappingKindNames, RoundTrip) {
  for (MappingKind k : {MappingKind::kJoint, MappingKind::kFuzzy, MappingKind::kHybrid}) {
    EXPECT_EQ(mapping_kind_from_name(mapping_kind_name(k)), k);
  }
  EXPECT_FALSE(mapping_kind_from_name("gesture").has_value());
  EXPECT_EQ(switch_mode_from_name("latched"), SwitchMode::kLatched);
  EXPECT_EQ(output_mode_name(OutputMode::kPose), "pose");
}

}  // namespace
}  // namespace teleop::mapping
