// The hand pipeline teleop-mapper and teleop-map share: for every mapping it gives what the
// mapping library gives, refuses another glove and bad values without changing its state,
// and names the config file on a bad mapping or model.

#include "teleop/pipeline/hand_pipeline.hpp"

#include <gtest/gtest.h>

#include <random>

#include "teleop/core/error.hpp"
#include "teleop/gloves/glove_model.hpp"
#include "teleop/synthetic/synthetic_gesture.hpp"
#include "teleop/synthetic/synthetic_glove.hpp"

namespace teleop::pipeline {
namespace {

constexpr std::int64_t kT0 = 1'700'000'000'000'000'000;
constexpr std::int64_t kStep = 10'000'000;  // 100 Hz

class Paper1 : public ::testing::TestWithParam<const char*> {};

TEST_P(Paper1, GivesWhatTheLibrarysHybridMappingGivesSampleBySample) {
  const config::MappingConfig config;
  HandPipeline hand(GetParam(), config, "");
  EXPECT_EQ(hand.glove(), GloveKind::kCyberGloveRaw22);
  EXPECT_EQ(hand.channels(), 22u);
  EXPECT_EQ(hand.joints(), 13u);
  mapping::HybridMapping library(*mapping::mapping_kind_from_name(GetParam()), config.joint_space,
                                 config.fuzzy, config.poses, config.hybrid);
  synthetic::SyntheticGloveConfig g;
  g.free_motion_s = 1.0;
  g.grasp_s = 1.0;
  synthetic::SyntheticGlove glove(g);
  HandOutput out;
  std::size_t pose = 0;
  for (int i = 0; i < 1000; ++i) {
    const std::vector<double> raw = glove.sample(i * 0.01);
    const std::int64_t stamp = kT0 + i * kStep;
    ASSERT_EQ(hand.step(GloveKind::kCyberGloveRaw22, raw, stamp, out), StepStatus::kOk);
    const auto want = library.step(raw, stamp);
    ASSERT_TRUE(want);
    EXPECT_EQ(command_mode_name(out.mode), mapping::output_mode_name(want->mode));
    EXPECT_EQ(out.grasp_type, mapping::gt_of(want->gt));
    EXPECT_EQ(out.progress, want->progress);
    EXPECT_EQ(out.alpha, want->alpha);
    ASSERT_EQ(out.joints, std::vector<double>(want->joints.begin(), want->joints.end()));
    pose += out.mode == CommandMode::kPose ? 1 : 0;
  }
  if (std::string(GetParam()) != "joint") {
    EXPECT_GT(pose, 100u);
  }
}

INSTANTIATE_TEST_SUITE_P(Mappings, Paper1, ::testing::Values("joint", "fuzzy", "hybrid"));

TEST(HandPipeline, RefusesAnotherGloveAndBadValuesLeavingItsStateAsItWas) {
  const config::MappingConfig config;
  HandPipeline hand("hybrid", config, "");
  HandPipeline twin("hybrid", config, "");
  synthetic::SyntheticGlove glove({});
  HandOutput out;
  HandOutput twin_out;
  std::vector<double> nan(22, 100.0);
  nan[6] = std::numeric_limits<double>::quiet_NaN();
  for (int i = 0; i < 300; ++i) {
    const std::vector<double> raw = glove.sample(i * 0.01);
    const std::int64_t stamp = kT0 + i * kStep;
    if (i % 7 == 0) {
      EXPECT_EQ(hand.step(GloveKind::kJointAngles20, raw, stamp, out), StepStatus::kWrongGlove);
      EXPECT_EQ(hand.step(GloveKind::kCyberGloveRaw22, nan, stamp, out), StepStatus::kBadValues);
      EXPECT_EQ(hand.step(GloveKind::kCyberGloveRaw22, std::vector<double>(21, 1.0), stamp, out),
                StepStatus::kBadValues);
    }
    ASSERT_EQ(hand.step(GloveKind::kCyberGloveRaw22, raw, stamp, out), StepStatus::kOk);
    ASSERT_EQ(twin.step(GloveKind::kCyberGloveRaw22, raw, stamp, twin_out), StepStatus::kOk);
    ASSERT_EQ(out.joints, twin_out.joints) << "sample " << i;
  }
}

TEST(HandPipeline, ReadsAnEighteenSensorGloveAsItsOwnModelAndMinusOneAsACount) {
  const config::MappingConfig config;  // nominal 0..255 on every channel
  for (const char* mapping : {"joint", "fuzzy", "hybrid"}) {
    HandPipeline h22(mapping, config, "");
    HandPipeline h18(mapping, config, "");
    EXPECT_TRUE(h18.reads(GloveKind::kCyberGloveRaw18));
    EXPECT_FALSE(h18.reads(GloveKind::kJointAngles20));
    EXPECT_EQ(h18.channels(GloveKind::kCyberGloveRaw18), 18u);
    synthetic::SyntheticGlove glove({});
    HandOutput o22, o18;
    for (int i = 0; i < 200; ++i) {
      const std::int64_t stamp = kT0 + i * kStep;
      std::vector<double> raw = glove.sample(i * 0.05);
      // The 18-sensor glove's sample: the 22 channels but the DIP ones.
      std::vector<double> raw18;
      for (const std::size_t c : gloves::kRaw18Channels) raw18.push_back(raw[c]);
      // With equal ranges, a distal channel read as its medium one is the medium's count.
      for (const std::size_t c : gloves::kRaw18Absent) raw[c] = raw[c - 1];
      ASSERT_EQ(h22.step(GloveKind::kCyberGloveRaw22, raw, stamp, o22), StepStatus::kOk);
      ASSERT_EQ(h18.step(GloveKind::kCyberGloveRaw18, raw18, stamp, o18), StepStatus::kOk);
      ASSERT_EQ(o18.joints, o22.joints) << mapping << ", sample " << i;
      ASSERT_EQ(o18.grasp_type, o22.grasp_type) << mapping << ", sample " << i;
    }
    EXPECT_EQ(h18.step(GloveKind::kCyberGloveRaw18, std::vector<double>(22, 100.0), kT0, o18),
              StepStatus::kBadValues);
  }
  // A 22-sensor sample holding -1 (out of range) is a count below x_min, not an absent
  // sensor: the index medium joint is scale((M + 0) / 2), not scale(M).
  HandPipeline hand("joint", config, "");
  std::vector<double> raw(22, 200.0);
  raw[8] = -1.0;  // index DIP
  HandOutput out;
  ASSERT_EQ(hand.step(GloveKind::kCyberGloveRaw22, raw, kT0, out), StepStatus::kOk);
  const mapping::Range r = config.joint_space.joint_ranges[mapping::kIndexMedium];
  EXPECT_NEAR(out.joints[mapping::kIndexMedium], r.min + (200.0 / 255.0) / 2.0 * (r.max - r.min),
              1e-12)
      << "the medium sensor counted twice";
}

class Paper2 : public ::testing::TestWithParam<const char*> {};

TEST_P(Paper2, GivesWhatTheLearnedMappingGivesOnTwentyJointAngles) {
  const std::string name = GetParam();
  const config::MappingConfig config;
  HandPipeline hand(name, config, "");
  EXPECT_EQ(hand.glove(), GloveKind::kJointAngles20);
  EXPECT_EQ(hand.channels(), 20u);
  EXPECT_EQ(hand.joints(), 12u);
  const auto& l = config.learned;
  std::optional<gesture::GestureMapping> g;
  std::optional<gesture::DirectMapping> d;
  if (name == "gesture") {
    g.emplace(gesture::load_gesture_model(l.gesture_model), l.waypoints);
  } else {
    d.emplace(gesture::load_direct_model(l.direct_model), l.groups, l.direct_model);
  }
  synthetic::GestureScript script({});
  HandOutput out;
  for (int i = 0; i < 500; ++i) {
    const auto s = script.sample(i * 0.02);
    const std::vector<double> angles(s.angles.begin(), s.angles.end());
    ASSERT_EQ(hand.step(GloveKind::kJointAngles20, angles, kT0 + i * kStep, out), StepStatus::kOk);
    const auto want = g ? g->map(angles) : d->map(angles);
    ASSERT_TRUE(want);
    EXPECT_EQ(out.mode, g ? CommandMode::kGesture : CommandMode::kDirect);
    EXPECT_EQ(out.grasp_type, want->gesture);
    EXPECT_EQ(out.progress, want->progress);
    EXPECT_EQ(out.alpha, (std::array<double, 9>{}));
    ASSERT_EQ(out.joints, std::vector<double>(want->motors.begin(), want->motors.end()));
  }
  EXPECT_EQ(hand.step(GloveKind::kCyberGloveRaw22, std::vector<double>(20, 0.1), kT0, out),
            StepStatus::kWrongGlove);
  EXPECT_EQ(hand.step(GloveKind::kJointAngles20, std::vector<double>(22, 0.1), kT0, out),
            StepStatus::kBadValues);
}

INSTANTIATE_TEST_SUITE_P(Mappings, Paper2, ::testing::Values("gesture", "direct"));

TEST(HandPipeline, NamesTheConfigFileOnAnUnknownMappingOrABadModel) {
  config::MappingConfig config;
  try {
    HandPipeline hand("telepathy", config, "m.yaml");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(
        e.what(),
        "m.yaml: mapping: got telepathy, expected joint, fuzzy, hybrid, gesture or direct");
  }
  config.learned.gesture_model = "/nonexistent/gesture.model";
  try {
    HandPipeline hand("gesture", config, "");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("(built-in defaults)"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("/nonexistent/gesture.model"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace teleop::pipeline
