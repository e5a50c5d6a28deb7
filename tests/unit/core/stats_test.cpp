// Series: nearest-rank percentiles, mean, min and max.

#include "teleop/core/stats.hpp"

#include <gtest/gtest.h>

namespace teleop {
namespace {

/// 1..10, added out of order so that sorting is exercised.
Series one_to_ten() {
  Series s;
  for (double v : {7.0, 3.0, 10.0, 1.0, 5.0, 9.0, 2.0, 8.0, 4.0, 6.0}) s.add(v);
  return s;
}

TEST(Series, TakesPercentilesByNearestRank) {
  const Series s = one_to_ten();
  EXPECT_EQ(s.percentile(10), 1.0);
  EXPECT_EQ(s.percentile(50), 5.0);
  EXPECT_EQ(s.percentile(51), 6.0);  // rank ceil(5.1) = 6
  EXPECT_EQ(s.percentile(90), 9.0);
  EXPECT_EQ(s.percentile(95), 10.0);  // rank ceil(9.5) = 10
  EXPECT_EQ(s.percentile(99), 10.0);
  EXPECT_EQ(s.percentile(100), 10.0);
}

TEST(Series, GivesTheSmallestValueAsThePercentileZero) {
  EXPECT_EQ(one_to_ten().percentile(0), 1.0);
}

TEST(Series, ClampsThePercentileToZeroToOneHundred) {
  const Series s = one_to_ten();
  EXPECT_EQ(s.percentile(-5), 1.0);
  EXPECT_EQ(s.percentile(150), 10.0);
}

TEST(Series, ComputesMeanMinAndMax) {
  const Series s = one_to_ten();
  EXPECT_EQ(s.count(), 10u);
  EXPECT_FALSE(s.empty());
  EXPECT_DOUBLE_EQ(s.mean(), 5.5);
  EXPECT_EQ(s.min(), 1.0);
  EXPECT_EQ(s.max(), 10.0);
}

TEST(Series, HandlesNegativeValues) {
  Series s;
  for (double v : {-3.0, -1.0, -2.0}) s.add(v);
  EXPECT_EQ(s.max(), -1.0);
  EXPECT_EQ(s.min(), -3.0);
  EXPECT_DOUBLE_EQ(s.mean(), -2.0);
  EXPECT_EQ(s.percentile(50), -2.0);
}

TEST(Series, ReportsZeroForEverySummaryWhenEmpty) {
  const Series s;
  EXPECT_TRUE(s.empty());
  EXPECT_EQ(s.count(), 0u);
  EXPECT_EQ(s.percentile(50), 0.0);
  EXPECT_EQ(s.mean(), 0.0);
  EXPECT_EQ(s.max(), 0.0);
  EXPECT_EQ(s.min(), 0.0);
}

TEST(Series, AccountsForValuesAddedAfterAPercentileWasTaken) {
  Series s;
  s.add(2.0);
  s.add(3.0);
  EXPECT_EQ(s.percentile(0), 2.0);
  s.add(1.0);
  EXPECT_EQ(s.percentile(0), 1.0);
  EXPECT_EQ(s.percentile(100), 3.0);
  EXPECT_DOUBLE_EQ(s.mean(), 2.0);
}

TEST(Series, GivesTheOnlyValueForEveryPercentileOfOne) {
  Series s;
  s.add(4.2);
  EXPECT_EQ(s.percentile(0), 4.2);
  EXPECT_EQ(s.percentile(50), 4.2);
  EXPECT_EQ(s.percentile(100), 4.2);
}

}  // namespace
}  // namespace teleop
