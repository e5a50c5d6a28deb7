// SyntheticGlove: a seeded scripted operator wearing a 22-channel CyberGlove.

#include "teleop/synthetic/synthetic_glove.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace teleop::synthetic {
namespace {

constexpr double kDt = 0.01;  // s, a 100 Hz glove
constexpr int kSamples = 2000;

TEST(SyntheticGlove, GivesTheSameSamplesForTheSameSeed) {
  SyntheticGloveConfig c;
  c.seed = 1234;
  SyntheticGlove a(c);
  SyntheticGlove b(c);
  for (int n = 0; n < kSamples; ++n) {
    const double t = n * kDt;
    ASSERT_EQ(a.sample(t), b.sample(t)) << "t = " << t << " s";
  }
}

TEST(SyntheticGlove, GivesDifferentNoiseForAnotherSeed) {
  SyntheticGloveConfig c;
  SyntheticGlove a(c);
  c.seed += 1;
  SyntheticGlove b(c);
  int differing = 0;
  for (int n = 0; n < 100; ++n) differing += a.sample(n * kDt) != b.sample(n * kDt) ? 1 : 0;
  EXPECT_GT(differing, 90);
}

TEST(SyntheticGlove, GivesTwentyTwoChannelsWithinTheRawRange) {
  SyntheticGlove glove(SyntheticGloveConfig{});
  for (int n = 0; n < kSamples; ++n) {
    const std::vector<double> raw = glove.sample(n * kDt);
    ASSERT_EQ(raw.size(), 22u);
    for (std::size_t c = 0; c < raw.size(); ++c) {
      ASSERT_TRUE(std::isfinite(raw[c]) && raw[c] >= 0.0 && raw[c] <= 255.0)
          << "channel " << c << " = " << raw[c] << " at t = " << n * kDt << " s";
    }
  }
}

TEST(SyntheticGlove, SaturatesHeavyNoiseIntoTheRawRange) {
  SyntheticGloveConfig c;
  c.noise_counts = 50.0;
  c.low_counts = 0.0;
  c.high_counts = 255.0;
  SyntheticGlove glove(c);
  bool hit_low = false;
  bool hit_high = false;
  for (int n = 0; n < kSamples; ++n) {
    for (double v : glove.sample(n * kDt)) {
      ASSERT_GE(v, 0.0);
      ASSERT_LE(v, 255.0);
      hit_low = hit_low || v == 0.0;
      hit_high = hit_high || v == 255.0;
    }
  }
  EXPECT_TRUE(hit_low);
  EXPECT_TRUE(hit_high);
}

TEST(SyntheticGlove, MovesEveryFingerBetweenOpenAndClosed) {
  SyntheticGloveConfig c;
  c.noise_counts = 0.5;
  SyntheticGlove glove(c);
  std::vector<double> lo(22, 255.0);
  std::vector<double> hi(22, 0.0);
  for (int n = 0; n < 400; ++n) {  // one 4 s period
    const std::vector<double> raw = glove.sample(n * kDt);
    for (std::size_t k = 0; k < raw.size(); ++k) {
      lo[k] = std::min(lo[k], raw[k]);
      hi[k] = std::max(hi[k], raw[k]);
    }
  }
  for (std::size_t k : {6u, 10u, 14u}) {  // index, middle and ring proximal flexion
    EXPECT_LT(lo[k], c.low_counts + 5.0) << "channel " << k;
    EXPECT_GT(hi[k], c.high_counts - 5.0) << "channel " << k;
  }
}

TEST(SyntheticGlove, SweepsTheThumbRollAcrossTheMidpoint) {
  // Algorithm 4 switches at norm(S_B^T) = 0.5; a 16 s session must exercise both branches.
  SyntheticGlove glove(SyntheticGloveConfig{});
  double lo = 255.0;
  double hi = 0.0;
  for (int n = 0; n < 1600; ++n) {
    const double roll = glove.sample(n * kDt)[2];
    lo = std::min(lo, roll);
    hi = std::max(hi, roll);
  }
  EXPECT_LT(lo, 0.4 * 255.0);
  EXPECT_GT(hi, 0.6 * 255.0);
}

}  // namespace
}  // namespace teleop::synthetic
