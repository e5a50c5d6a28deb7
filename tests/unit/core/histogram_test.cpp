// Histogram: exact count, min, max and mean; percentiles within the stated relative error of
// the exact nearest-rank percentiles of the sorted data; fixed memory.

#include "teleop/core/histogram.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "teleop/core/error.hpp"
#include "teleop/core/stats.hpp"

namespace teleop {
namespace {

/// The exact nearest-rank percentile, as Series takes it.
double exact(std::vector<double> v, double q) {
  Series s;
  for (double x : v) s.add(x);
  return s.percentile(q);
}

/// |reported - true| within the bound the header states for `o`.
void expect_within_bound(double reported, double truth, const Histogram::Options& o,
                         const std::string& what) {
  const double mag = std::abs(truth);
  if (mag < o.lowest) {
    EXPECT_LT(std::abs(reported - truth), o.lowest) << what;
  } else if (mag < o.highest) {
    // 1e-12: the rounding of log() and exp() at a bin edge.
    EXPECT_LE(std::abs(reported - truth), (o.relative_error + 1e-12) * mag)
        << what << ": reported " << reported << ", true " << truth;
  }
}

void check_against_sorted(const std::vector<double>& values, const Histogram::Options& o) {
  Histogram h(o);
  for (double v : values) h.add(v);
  ASSERT_EQ(h.count(), values.size());
  EXPECT_EQ(h.min(), *std::min_element(values.begin(), values.end()));
  EXPECT_EQ(h.max(), *std::max_element(values.begin(), values.end()));
  EXPECT_NEAR(
      h.mean(),
      std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(values.size()),
      1e-9 * (1 + std::abs(h.mean())));
  for (double q : {0.0, 0.1, 1.0, 10.0, 25.0, 50.0, 75.0, 90.0, 99.0, 99.9, 99.99, 100.0}) {
    expect_within_bound(h.percentile(q), exact(values, q), o, "q=" + std::to_string(q));
  }
}

TEST(Histogram, ReportsZeroForEverySummaryWhenEmpty) {
  const Histogram h;
  EXPECT_TRUE(h.empty());
  EXPECT_EQ(h.count(), 0u);
  EXPECT_EQ(h.percentile(50), 0.0);
  EXPECT_EQ(h.mean(), 0.0);
  EXPECT_EQ(h.min(), 0.0);
  EXPECT_EQ(h.max(), 0.0);
  const auto s = h.summary();
  EXPECT_EQ(s.count, 0u);
  EXPECT_EQ(s.p99, 0.0);
}

TEST(Histogram, GivesTheOnlyValueExactlyForEveryPercentileOfOne) {
  Histogram h;
  h.add(4.2);
  for (double q : {0.0, 50.0, 99.0, 100.0}) EXPECT_EQ(h.percentile(q), 4.2) << q;
  EXPECT_EQ(h.mean(), 4.2);
}

TEST(Histogram, KeepsMinAndMaxExactAsTheExtremePercentiles) {
  Histogram h;
  for (double v : {3.3, 1.234567, 9.87654321, 5.0}) h.add(v);
  EXPECT_EQ(h.percentile(0), 1.234567);
  EXPECT_EQ(h.percentile(100), 9.87654321);
}

TEST(Histogram, MatchesSortedDataWithinTheBoundOnSeededLogNormalLatencies) {
  std::mt19937_64 rng(42);
  std::lognormal_distribution<double> latency_ms(0.0, 1.5);
  for (int run = 0; run < 5; ++run) {
    std::vector<double> v(20'000 + 7 * static_cast<std::size_t>(run));
    for (double& x : v) x = latency_ms(rng);
    check_against_sorted(v, {});
  }
}

TEST(Histogram, MatchesSortedDataWithinTheBoundForEachRelativeError) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.01, 500.0);
  for (double e : {0.001, 0.01, 0.05, 0.2, 0.5}) {
    std::vector<double> v(5'000);
    for (double& x : v) x = u(rng);
    SCOPED_TRACE(e);
    check_against_sorted(v, {.lowest = 1e-3, .highest = 1e6, .relative_error = e});
  }
}

TEST(Histogram, HandlesNegativeAndZeroValuesWithinTheBound) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> err_ms(0.0, 2.0);
  std::vector<double> v(10'000);
  for (double& x : v) x = err_ms(rng);
  v.push_back(0.0);
  v.push_back(-0.0);
  v.push_back(1e-6);  // inside the zero bin
  check_against_sorted(v, {});
  Histogram h;
  for (double x : {-3.0, -1.0, -2.0}) h.add(x);
  EXPECT_EQ(h.min(), -3.0);
  EXPECT_EQ(h.max(), -1.0);
  EXPECT_DOUBLE_EQ(h.mean(), -2.0);
  EXPECT_NEAR(h.percentile(50), -2.0, 0.02);
}

TEST(Histogram, CountsOverflowAndKeepsTheTrueMaximum) {
  Histogram h({.lowest = 1.0, .highest = 100.0, .relative_error = 0.01});
  for (int i = 0; i < 98; ++i) h.add(10.0);
  h.add(5e3);
  h.add(1e9);
  EXPECT_EQ(h.overflow(), 2u);
  EXPECT_EQ(h.max(), 1e9);
  EXPECT_EQ(h.percentile(100), 1e9);
  // Rank 99 is an overflow value: reported at the edge of the resolved range, never below.
  EXPECT_EQ(h.percentile(99), 100.0);
  EXPECT_NEAR(h.percentile(50), 10.0, 0.1);
  h.add(-1e9);
  EXPECT_EQ(h.overflow(), 3u);
  EXPECT_EQ(h.percentile(0), -1e9);
}

TEST(Histogram, RejectsNonFiniteValuesAndCountsThem) {
  Histogram h;
  h.add(std::numeric_limits<double>::quiet_NaN());
  h.add(std::numeric_limits<double>::infinity());
  h.add(1.0);
  EXPECT_EQ(h.count(), 1u);
  EXPECT_EQ(h.rejected(), 2u);
  EXPECT_EQ(h.max(), 1.0);
  EXPECT_EQ(h.mean(), 1.0);
}

TEST(Histogram, ValuesOnBinEdgesStayWithinTheBound) {
  const Histogram::Options o{.lowest = 1.0, .highest = 1e3, .relative_error = 0.01};
  const double gamma = 1.01 / 0.99;
  std::vector<double> v;
  for (int i = 0; i < 340; ++i) {
    const double edge = std::pow(gamma, i);
    v.push_back(edge);
    v.push_back(std::nextafter(edge, 0.0));
  }
  for (double x : v) {
    Histogram h(o);
    h.add(0.5);  // so that the percentile is not the exact minimum or maximum
    h.add(x);
    h.add(2e3);
    expect_within_bound(h.percentile(50), x, o, "edge " + std::to_string(x));
  }
}

TEST(Histogram, MergesToTheSameSummaryAsOneHistogramOfAll) {
  std::mt19937_64 rng(11);
  std::exponential_distribution<double> d(0.5);
  Histogram all, a, b;
  for (int i = 0; i < 3000; ++i) {
    const double x = d(rng);
    all.add(x);
    (i % 3 == 0 ? a : b).add(x);
  }
  a.merge(b);
  EXPECT_EQ(a.count(), all.count());
  EXPECT_EQ(a.min(), all.min());
  EXPECT_EQ(a.max(), all.max());
  for (double q : {1.0, 50.0, 99.0}) EXPECT_EQ(a.percentile(q), all.percentile(q));
  EXPECT_THROW(a.merge(Histogram({.lowest = 1e-2})), ConfigError);
}

TEST(Histogram, ClearEmptiesIt) {
  Histogram h;
  h.add(1.0);
  h.add(std::numeric_limits<double>::quiet_NaN());
  h.clear();
  EXPECT_TRUE(h.empty());
  EXPECT_EQ(h.rejected(), 0u);
  h.add(7.0);
  EXPECT_EQ(h.min(), 7.0);
  EXPECT_EQ(h.percentile(50), 7.0);
}

TEST(Histogram, KeepsItsMemoryFixedOverMillionsOfValues) {
  Histogram h;
  const std::size_t before = h.memory_bytes();
  EXPECT_LT(before, 20'000u);  // the header's figure for the defaults: about 17 KB
  std::mt19937_64 rng(5);
  std::lognormal_distribution<double> d(0.0, 3.0);
  for (int i = 0; i < 3'000'000; ++i) h.add(d(rng));
  EXPECT_EQ(h.memory_bytes(), before);
  EXPECT_EQ(h.count(), 3'000'000u);
}

TEST(Histogram, RefusesBinsThatCannotHoldTheBound) {
  EXPECT_THROW(Histogram({.lowest = 0.0}), ConfigError);
  EXPECT_THROW(Histogram({.lowest = 1.0, .highest = 1.0}), ConfigError);
  EXPECT_THROW(Histogram({.highest = std::numeric_limits<double>::infinity()}), ConfigError);
  EXPECT_THROW(Histogram({.relative_error = 0.0}), ConfigError);
  EXPECT_THROW(Histogram({.relative_error = 0.6}), ConfigError);
  try {
    Histogram({.relative_error = -1});
    FAIL() << "no throw";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "relative_error");
    EXPECT_NE(std::string(e.what()).find("(0, 0.5]"), std::string::npos) << e.what();
  }
}

TEST(Histogram, RebinsOntoCoarseEdgesWithEveryCountKeptAndValuesNearTheirBin) {
  Histogram h;
  std::mt19937_64 rng(7);
  std::lognormal_distribution<double> latency(0.0, 1.5);
  std::vector<double> values;
  for (int i = 0; i < 20000; ++i) values.push_back(latency(rng));
  values.push_back(0.0);   // the zero bin: below the first edge
  values.push_back(-3.0);  // negative: below the first edge
  values.push_back(5e6);   // overflow: the last coarse bin
  for (double v : values) h.add(v);
  const std::vector<double> edges{0.01, 0.1, 1.0, 10.0, 100.0};
  const auto counts = h.counts_in(edges);
  ASSERT_EQ(counts.size(), edges.size() + 1);
  EXPECT_EQ(std::accumulate(counts.begin(), counts.end(), std::uint64_t{0}), h.count());
  // Against the exact counts: a value moves to a neighbour only within 1 % of an edge.
  std::vector<std::uint64_t> exact_counts(edges.size() + 1, 0), near_edge(edges.size() + 1, 0);
  for (double v : values) {
    const auto j =
        static_cast<std::size_t>(std::upper_bound(edges.begin(), edges.end(), v) - edges.begin());
    ++exact_counts[j];
    for (double e : edges) {
      if (std::abs(v - e) <= 0.011 * e) ++near_edge[j];
    }
  }
  for (std::size_t j = 0; j < counts.size(); ++j) {
    const auto diff =
        counts[j] > exact_counts[j] ? counts[j] - exact_counts[j] : exact_counts[j] - counts[j];
    const std::uint64_t slack = near_edge[j] + (j > 0 ? near_edge[j - 1] : 0) +
                                (j + 1 < counts.size() ? near_edge[j + 1] : 0);
    EXPECT_LE(diff, slack) << "coarse bin " << j << ": " << counts[j] << " vs " << exact_counts[j];
  }
  EXPECT_GE(counts.front(), 2u);  // 0 and -3
  EXPECT_GE(counts.back(), 1u);   // 5e6
  EXPECT_TRUE(h.counts_in({}).empty());
  EXPECT_EQ(Histogram().counts_in(edges), std::vector<std::uint64_t>(edges.size() + 1, 0));
}

TEST(Histogram, SaysInItsSummaryThatPercentilesAreBoundedEstimates) {
  Histogram h;
  h.add(1.0);
  h.add(2.0);
  const std::string json = h.summary().to_json();
  EXPECT_NE(json.find("\"relative_error\": 0.01"), std::string::npos) << json;
  EXPECT_NE(json.find("\"estimate\": \"fixed-bin histogram\""), std::string::npos) << json;
  EXPECT_NE(json.find("\"count\": 2"), std::string::npos) << json;
  const std::string line = describe(h.summary(), "ms");
  EXPECT_NE(line.find("within +-1 %"), std::string::npos) << line;
}

// The refusal names the value given: a NaN or an infinity as such, not as the 0 that the JSON
// summary writes for a non-finite number.
TEST(Histogram, NamesANonFiniteBoundAsGiven) {
  try {
    Histogram({.lowest = std::numeric_limits<double>::quiet_NaN()});
    FAIL() << "no throw";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("got nan"), std::string::npos) << e.what();
  }
  try {
    Histogram({.highest = std::numeric_limits<double>::infinity()});
    FAIL() << "no throw";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("got inf"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace teleop
