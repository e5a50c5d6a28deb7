// synthetic_wrist: a scripted wrist circling with a dead-man switch released 1 s in every N s.

#include "teleop/synthetic/synthetic_wrist.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace teleop::synthetic {
namespace {

constexpr double kDt = 0.001;  // s

TEST(SyntheticWrist, GivesAUnitQuaternion) {
  const SyntheticWristConfig c;
  for (int n = 0; n < 20000; ++n) {
    const WristSample s = synthetic_wrist(c, n * kDt);
    ASSERT_NEAR(s.orientation.norm(), 1.0, 1e-12) << "t = " << n * kDt << " s";
  }
}

TEST(SyntheticWrist, CirclesWithTheConfiguredRadius) {
  SyntheticWristConfig c;
  c.radius_m = 0.25;
  for (int n = 0; n < 8000; ++n) {
    const WristSample s = synthetic_wrist(c, n * kDt);
    ASSERT_TRUE(s.position.allFinite());
    ASSERT_NEAR(s.position.norm(), 0.25, 1e-12) << "t = " << n * kDt << " s";
  }
  // One period brings the wrist back to where it started.
  EXPECT_NEAR((synthetic_wrist(c, c.period_s).position - synthetic_wrist(c, 0.0).position).norm(),
              0.0, 1e-12);
}

/// The seconds the switch is released in [begin, begin + length), sampled every kDt.
double released_seconds(const SyntheticWristConfig& c, double begin, double length) {
  int released = 0;
  const int n = static_cast<int>(std::lround(length / kDt));
  for (int i = 0; i < n; ++i) released += synthetic_wrist(c, begin + (i + 0.5) * kDt).deadman ? 0 : 1;
  return released * kDt;
}

TEST(SyntheticWrist, ReleasesTheDeadmanForOneSecondInEveryCycle) {
  for (double every : {5.0, 3.0, 10.0}) {
    SyntheticWristConfig c;
    c.release_every_s = every;
    for (int cycle = 0; cycle < 4; ++cycle) {
      EXPECT_NEAR(released_seconds(c, cycle * every, every), 1.0, 2 * kDt)
          << "release_every_s = " << every << ", cycle " << cycle;
    }
  }
}

TEST(SyntheticWrist, ReleasesTheDeadmanInTheLastSecondOfEachCycle) {
  const SyntheticWristConfig c;  // every 5 s
  for (int cycle = 0; cycle < 4; ++cycle) {
    const double start = 5.0 * cycle;
    EXPECT_TRUE(synthetic_wrist(c, start + 0.1).deadman) << "cycle " << cycle;
    EXPECT_TRUE(synthetic_wrist(c, start + 3.9).deadman) << "cycle " << cycle;
    EXPECT_FALSE(synthetic_wrist(c, start + 4.1).deadman) << "cycle " << cycle;
    EXPECT_FALSE(synthetic_wrist(c, start + 4.9).deadman) << "cycle " << cycle;
  }
}

TEST(SyntheticWrist, HoldsTheDeadmanAtTheStartOfTheSession) {
  EXPECT_TRUE(synthetic_wrist(SyntheticWristConfig{}, 0.0).deadman);
}

}  // namespace
}  // namespace teleop::synthetic
