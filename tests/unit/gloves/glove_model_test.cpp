// The one check of a glove sample against its model (teleop::gloves, glove_model.hpp), and
// the rate cap of the glove sources (rate_cap.hpp).

#include "teleop/gloves/glove_model.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "teleop/gloves/rate_cap.hpp"

namespace teleop::gloves {
namespace {

std::string check(GloveKind k, const std::vector<double>& v) { return check_glove_values(k, v); }

TEST(GloveModel, ACyberGloveSampleIs22CountsFrom1To255AndMinusOneIsNoMarker) {
  std::vector<double> v(22, 128.0);
  EXPECT_EQ(check(GloveKind::kCyberGloveRaw22, v), "");
  v[0] = 1.0;
  v[1] = 255.0;
  v[9] = 37.25;  // a synthetic operator's noisy count
  EXPECT_EQ(check(GloveKind::kCyberGloveRaw22, v), "");
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  // What a replay of a bad session published before: each is refused, naming the value. -1
  // among them: absence is a model's (cyberglove_raw18), never a value.
  for (const double bad : {nan, inf, -inf, 1e9, -5.0, 300.0, 0.0, -0.0, 0.5, -1.0, -1.5, 255.5,
                           std::numeric_limits<double>::denorm_min()}) {
    std::vector<double> b(22, 128.0);
    b[5] = bad;
    const std::string p = check(GloveKind::kCyberGloveRaw22, b);
    EXPECT_EQ(p.rfind("value 5 is ", 0), 0u) << bad << ": " << p;
    EXPECT_NE(p.find("(expected a raw count 1..255)"), std::string::npos) << p;
  }
  std::vector<double> b(22, 128.0);
  b[3] = nan;
  EXPECT_EQ(check(GloveKind::kCyberGloveRaw22, b), "value 3 is nan (expected a raw count 1..255)");
  b[3] = 300.0;
  EXPECT_EQ(check(GloveKind::kCyberGloveRaw22, b), "value 3 is 300 (expected a raw count 1..255)");
  b[3] = 128.0;
  b[8] = -1.0;  // once read as an absent DIP sensor
  EXPECT_EQ(check(GloveKind::kCyberGloveRaw22, b), "value 8 is -1 (expected a raw count 1..255)");
}

TEST(GloveModel, An18SensorCyberGloveSampleIs18CountsFrom1To255) {
  EXPECT_EQ(check(GloveKind::kCyberGloveRaw18, std::vector<double>(18, 128.0)), "");
  EXPECT_EQ(check(GloveKind::kCyberGloveRaw18, std::vector<double>(22, 128.0)),
            "22 values (expected 18 for cyberglove_raw18)");
  std::vector<double> b(18, 128.0);
  b[17] = -1.0;
  EXPECT_EQ(check(GloveKind::kCyberGloveRaw18, b), "value 17 is -1 (expected a raw count 1..255)");
  b[17] = 0.0;
  EXPECT_EQ(check(GloveKind::kCyberGloveRaw18, b), "value 17 is 0 (expected a raw count 1..255)");
  // Its values are the 22 channels but the four DIP ones, in channel order.
  std::vector<std::size_t> all(kRaw18Channels.begin(), kRaw18Channels.end());
  all.insert(all.end(), kRaw18Absent.begin(), kRaw18Absent.end());
  std::sort(all.begin(), all.end());
  for (std::size_t c = 0; c < 22; ++c) EXPECT_EQ(all[c], c);
  EXPECT_TRUE(std::is_sorted(kRaw18Channels.begin(), kRaw18Channels.end()));
  EXPECT_EQ(glove_kind_from_name("cyberglove_raw18"), GloveKind::kCyberGloveRaw18);
  EXPECT_EQ(glove_kind_from_name("cyberglove_raw22"), GloveKind::kCyberGloveRaw22);
  EXPECT_EQ(glove_kind_from_name("joint_angles20"), GloveKind::kJointAngles20);
  EXPECT_FALSE(glove_kind_from_name("cyberglove"));
}

TEST(GloveModel, AJointAngleSampleIs20FiniteAnglesWithin2Pi) {
  std::vector<double> v(20, 0.3);
  v[0] = -2.0 * std::numbers::pi;
  v[1] = 2.0 * std::numbers::pi;
  v[2] = std::numeric_limits<double>::denorm_min();  // a tiny angle is an angle
  EXPECT_EQ(check(GloveKind::kJointAngles20, v), "");
  for (const double bad : {std::numeric_limits<double>::quiet_NaN(),
                           std::numeric_limits<double>::infinity(), 1e9, -7.0, 6.3}) {
    std::vector<double> b(20, 0.3);
    b[19] = bad;
    EXPECT_EQ(check(GloveKind::kJointAngles20, b).rfind("value 19 is ", 0), 0u) << bad;
  }
  std::vector<double> b(20, 0.3);
  b[4] = -1.0;  // no absent marker in this model: -1 rad is an angle, -7 is not
  EXPECT_EQ(check(GloveKind::kJointAngles20, b), "");
}

TEST(GloveModel, AWrongValueCountIsRefusedNamingTheModel) {
  EXPECT_EQ(check(GloveKind::kCyberGloveRaw22, std::vector<double>(20, 10.0)),
            "20 values (expected 22 for cyberglove_raw22)");
  EXPECT_EQ(check(GloveKind::kJointAngles20, std::vector<double>(22, 0.1)),
            "22 values (expected 20 for joint_angles20)");
  EXPECT_EQ(check(GloveKind::kJointAngles20, {}), "0 values (expected 20 for joint_angles20)");
}

TEST(RateCap, AFloodBecomesOneSampleAPeriodAndTheLatestWins) {
  RateCap cap(100.0);  // 10 ms
  constexpr std::int64_t kMs = 1'000'000;
  std::int64_t published = 0;
  int latest_published = -1;
  int held = -1;
  // 2000 samples 50 us apart: 100 ms of a 20 kHz flood.
  for (int i = 0; i < 2000; ++i) {
    const std::int64_t now = i * kMs / 20;
    if (cap.take_due(now)) {
      ++published;
      latest_published = held;
    }
    if (cap.offer(now) == RateCap::Offer::kPublish) {
      ++published;
      latest_published = i;
    } else {
      held = i;
    }
  }
  ASSERT_TRUE(cap.due_ns().has_value());
  EXPECT_TRUE(cap.take_due(*cap.due_ns()));
  ++published;
  latest_published = held;
  EXPECT_EQ(published, 11);  // at 0, 10, ..., 90 ms and the last held one at 100 ms
  EXPECT_EQ(latest_published, 1999) << "the newest sample is the one published";
  EXPECT_EQ(cap.superseded(), 2000u - 11u);
  EXPECT_FALSE(cap.due_ns().has_value());
}

TEST(RateCap, ABurstPassesAtOnceAndAFloodStillGetsTheRateTimesTheSpanPlusTheBurst) {
  RateCap cap(100.0, RateCap::burst_for(100.0));  // 10 ms, bursts of 10
  EXPECT_EQ(RateCap::burst_for(100.0), 10);
  EXPECT_EQ(RateCap::burst_for(5.0), 1);
  constexpr std::int64_t kMs = 1'000'000;
  // Ten samples at once (a source held off the CPU catching up): every one published.
  for (int i = 0; i < 10; ++i) EXPECT_EQ(cap.offer(i * 1000), RateCap::Offer::kPublish) << i;
  // Then a 20 kHz flood until 100 ms: one more every 10 ms, the newest winning.
  int published = 10;
  int latest_published = 9, held = -1;
  for (int i = 10; i < 2000; ++i) {
    const std::int64_t now = i * kMs / 20;
    if (cap.take_due(now)) {
      ++published;
      latest_published = held;
    }
    if (cap.offer(now) == RateCap::Offer::kPublish) {
      ++published;
      latest_published = i;
    } else {
      held = i;
    }
  }
  ASSERT_TRUE(cap.due_ns().has_value());
  EXPECT_EQ(*cap.due_ns(), 100 * kMs);
  EXPECT_TRUE(cap.take_due(*cap.due_ns()));
  ++published;
  latest_published = held;
  // 100 ms at 100 a second, plus the burst: 10 at 0, one at 10, 20, ..., 90 ms, the last held
  // one at 100 ms.
  EXPECT_EQ(published, 20);
  EXPECT_EQ(latest_published, 1999);
  EXPECT_EQ(cap.superseded(), 2000u - 20u);
}

TEST(RateCap, SamplesBelowTheRatePassAtOnceAndNoneIsLost) {
  RateCap cap(100.0);
  for (int i = 0; i < 50; ++i) {
    EXPECT_FALSE(cap.take_due(i * 12'000'000));
    EXPECT_EQ(cap.offer(i * 12'000'000), RateCap::Offer::kPublish) << i;
  }
  EXPECT_EQ(cap.superseded(), 0u);
}

TEST(RateCap, AHeldSampleIsDueOnePeriodAfterThePublishedOne) {
  RateCap cap(50.0);  // 20 ms
  EXPECT_EQ(cap.offer(1'000), RateCap::Offer::kPublish);
  EXPECT_EQ(cap.offer(5'000'000), RateCap::Offer::kHold);
  EXPECT_EQ(cap.due_ns(), 20'001'000);
  EXPECT_FALSE(cap.take_due(20'000'999));
  EXPECT_TRUE(cap.take_due(20'001'000));
  EXPECT_FALSE(cap.take_due(60'000'000));  // nothing held any more
  EXPECT_EQ(cap.superseded(), 0u);
}

}  // namespace
}  // namespace teleop::gloves
