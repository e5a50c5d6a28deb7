// The delay and fault injection of the reader path: properties, schedule, delay line.

#include <gtest/gtest.h>

#include <atomic>
#include <mutex>
#include <random>
#include <thread>
#include <vector>

#include "../../integration/support/wait.hpp"
#include "teleop/core/error.hpp"
#include "teleop/core/time.hpp"
#include "teleop/dds/delay.hpp"
#include "teleop/dds/delay_line.hpp"

namespace teleop::dds {
namespace {

using eprosima::fastrtps::rtps::Property;
using eprosima::fastrtps::rtps::PropertyPolicy;

PropertyPolicy props(std::vector<std::pair<std::string, std::string>> kv) {
  PropertyPolicy p;
  for (auto& [k, v] : kv) p.properties().emplace_back(k, v);
  return p;
}

std::string error_of(const PropertyPolicy& p) {
  try {
    parse_delay_policy(p, "q.xml: data_reader profile t");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(DelayPolicy, DefaultsToNoInjection) {
  const DelayPolicy p = parse_delay_policy(props({}), "q.xml");
  EXPECT_FALSE(p.active());
  EXPECT_EQ(p.delay_ns, 0);
  EXPECT_EQ(p.reference, DelayPolicy::Reference::kSource);
}

TEST(DelayPolicy, ReadsEveryProperty) {
  const DelayPolicy p = parse_delay_policy(
      props({{"teleop.delay.ms", "1000"}, {"teleop.delay.jitter_ms", "2.5"},
             {"teleop.delay.drop_ratio", "0.25"}, {"teleop.delay.reference", "reception"},
             {"teleop.delay.seed", "9"}, {"fastdds.other", "x"}}),
      "q.xml");
  EXPECT_TRUE(p.active());
  EXPECT_EQ(p.delay_ns, 1'000'000'000);
  EXPECT_EQ(p.jitter_ns, 2'500'000);
  EXPECT_DOUBLE_EQ(p.drop_ratio, 0.25);
  EXPECT_EQ(p.reference, DelayPolicy::Reference::kReception);
  EXPECT_EQ(p.seed, 9u);
}

TEST(DelayPolicy, RefusesANonNumberNamingFileProfileAndProperty) {
  EXPECT_EQ(error_of(props({{"teleop.delay.ms", "1s"}})),
            "q.xml: data_reader profile t: property teleop.delay.ms: got '1s', expected a delay "
            "in ms in [0, 600000]");
}

TEST(DelayPolicy, RefusesADropRatioAboveOne) {
  EXPECT_EQ(error_of(props({{"teleop.delay.drop_ratio", "1.5"}})),
            "q.xml: data_reader profile t: property teleop.delay.drop_ratio: got '1.5', expected "
            "a ratio in [0, 1]");
}

TEST(DelayPolicy, RefusesAnUnknownTeleopProperty) {
  EXPECT_NE(error_of(props({{"teleop.delay.msec", "3"}})).find("an unknown teleop property"),
            std::string::npos);
}

TEST(DelayPolicy, RefusesAnUnknownReference) {
  EXPECT_EQ(error_of(props({{"teleop.delay.reference", "wall"}})),
            "q.xml: data_reader profile t: property teleop.delay.reference: got 'wall', expected "
            "source or reception");
}

TEST(DelaySchedule, IsDueAtTheSourceStampPlusTheDelay) {
  DelayPolicy p;
  p.delay_ns = 1'000'000'000;
  DelaySchedule s(p);
  EXPECT_EQ(s.admit(5'000, 9'000), 1'000'005'000);
}

TEST(DelaySchedule, CountsFromReceptionWhenAskedTo) {
  DelayPolicy p;
  p.delay_ns = 1'000;
  p.reference = DelayPolicy::Reference::kReception;
  DelaySchedule s(p);
  EXPECT_EQ(s.admit(5'000, 9'000), 10'000);
}

TEST(DelaySchedule, KeepsArrivalOrderAndStaysWithinTheJitter) {
  DelayPolicy p;
  p.delay_ns = 10'000'000;
  p.jitter_ns = 5'000'000;
  DelaySchedule s(p);
  std::int64_t last = 0;
  for (std::int64_t i = 0; i < 10'000; ++i) {
    const std::int64_t source = i * 1'000'000;  // 1 kHz
    const auto due = s.admit(source, source);
    ASSERT_TRUE(due.has_value());
    EXPECT_GE(*due, last) << "sample " << i << " would overtake the one before it";
    EXPECT_GE(*due, source + p.delay_ns);
    // Above delay + jitter only when held back by an earlier sample.
    EXPECT_LE(*due, std::max(source + p.delay_ns + p.jitter_ns, last));
    last = *due;
  }
}

TEST(DelaySchedule, DropsTheConfiguredShareReproducibly) {
  DelayPolicy p;
  p.drop_ratio = 0.1;
  p.seed = 3;
  DelaySchedule a(p), b(p);
  std::size_t dropped = 0;
  for (int i = 0; i < 20'000; ++i) {
    const bool da = !a.admit(i, i).has_value();
    const bool db = !b.admit(i, i).has_value();
    ASSERT_EQ(da, db) << "the same seed must drop the same samples (sample " << i << ")";
    dropped += da ? 1 : 0;
  }
  EXPECT_EQ(a.dropped(), dropped);
  EXPECT_NEAR(static_cast<double>(dropped) / 20'000.0, 0.1, 0.01);
}

TEST(DelayLine, ReleasesEverySampleInOrderAndNeverEarly) {
  DelayPolicy p;
  p.delay_ns = 50'000'000;
  p.jitter_ns = 5'000'000;
  std::mutex mutex;
  std::vector<int> order;
  std::vector<std::int64_t> early_by;  // ns before due, if any
  {
    DelayLine<int> line(p, [&](const int& v, const SampleMeta& m) {
      const std::int64_t now = realtime_ns();
      const std::lock_guard lock(mutex);
      order.push_back(v);
      if (now < m.source_stamp_ns + p.delay_ns) early_by.push_back(m.source_stamp_ns + p.delay_ns - now);
    });
    for (int i = 0; i < 200; ++i) {
      const std::int64_t now = realtime_ns();
      line.push(i, SampleMeta{now, now});
      std::this_thread::sleep_for(std::chrono::microseconds(500));  // not a wait: 2 kHz
    }
    EXPECT_TRUE(teleop::testing::wait_until([&] { return line.stats().released == 200u; },
                                            std::chrono::seconds(5), "all 200 samples released"));
    const DelayStats stats = line.stats();
    EXPECT_EQ(stats.released, 200u);
    EXPECT_GE(stats.error_mean_ms, 0.0);
  }
  ASSERT_EQ(order.size(), 200u);
  for (int i = 0; i < 200; ++i) EXPECT_EQ(order[static_cast<std::size_t>(i)], i);
  EXPECT_TRUE(early_by.empty()) << early_by.size() << " samples released before they were due";
}

TEST(DelayLine, StopsPromptlyWithSamplesInFlight) {
  DelayPolicy p;
  p.delay_ns = 10'000'000'000;  // 10 s
  std::atomic<int> delivered{0};
  const std::int64_t start = monotonic_ns();
  {
    DelayLine<int> line(p, [&](const int&, const SampleMeta&) { ++delivered; });
    const std::int64_t now = realtime_ns();
    for (int i = 0; i < 1000; ++i) line.push(i, SampleMeta{now, now});
    // Not a wait: the line's thread holds the samples a while before it is destroyed.
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  EXPECT_EQ(delivered.load(), 0);
  EXPECT_LT(monotonic_ns() - start, 2 * kNsPerS) << "destruction waited for the delay";
}

}  // namespace
}  // namespace teleop::dds
