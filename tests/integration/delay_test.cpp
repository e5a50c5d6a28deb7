// Delay injection by QoS profile, over real Fast DDS: a reader whose profile carries
// teleop.delay.ms sees each sample at its source timestamp plus the delay, in order; bad
// properties are refused; and the whole hand pipeline under config/qos/delay_1s.xml shows
// the paper's 1 s condition without tripping the hand server's staleness check, while a
// stopped operator still does.

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <fstream>
#include <mutex>
#include <thread>

#include "support/process.hpp"
#include "teleop/core/time.hpp"
#include "teleop/dds/participant.hpp"

namespace teleop::testing {
namespace {

using namespace std::chrono_literals;

std::string profile_with(const std::string& properties) {
  const std::string path = temp_path("delay.xml");
  std::ofstream(path) << R"(<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <participant profile_name="teleop_participant"><rtps><name>delay-test</name></rtps></participant>
    <data_writer profile_name="teleop/hand/command">
      <qos><reliability><kind>RELIABLE</kind></reliability>
        <deadline><period><sec>10</sec></period></deadline></qos>
    </data_writer>
    <data_reader profile_name="teleop/arm/command">
      <qos><deadline><period><sec>10</sec></period></deadline></qos>
    </data_reader>
    <data_reader profile_name="teleop/hand/command">
      <qos><reliability><kind>RELIABLE</kind></reliability>
        <deadline><period><sec>10</sec></period></deadline></qos>
      <propertiesPolicy><properties>)" + properties + R"(</properties></propertiesPolicy>
    </data_reader>
  </profiles>
</dds>
)";
  return path;
}

TEST(DelayProfile, ReaderSeesEverySampleAtItsSourceStampPlusTheDelayInOrder) {
  TestDomain domain;
  const std::string qos =
      profile_with("<property><name>teleop.delay.ms</name><value>200</value></property>");
  dds::Participant participant({domain.id(), qos, "delay-test"});
  std::mutex mutex;
  std::vector<std::uint64_t> seqs;
  std::vector<double> added_ms;
  dds::Reader<HandCommandPubSubType> reader(
      participant, dds::kHandCommand, [&](const HandCommand& c, const dds::SampleMeta& m) {
        const std::int64_t now = realtime_ns();
        const std::lock_guard lock(mutex);
        seqs.push_back(c.header().seq());
        added_ms.push_back(static_cast<double>(now - m.source_stamp_ns) * 1e-6);
      });
  dds::Writer<HandCommandPubSubType> writer(participant, dds::kHandCommand);
  ASSERT_TRUE(eventually([&] { return writer.matched() >= 1; }, 5s));
  for (std::uint64_t i = 0; i < 100; ++i) {
    HandCommand c;
    c.header().seq(i);
    c.header().stamp_ns(realtime_ns());
    ASSERT_TRUE(writer.write(c));
    std::this_thread::sleep_for(10ms);  // not a wait: the commands' 100 Hz
  }
  ASSERT_TRUE(eventually([&] {
    const std::lock_guard lock(mutex);
    return seqs.size() == 100;
  }, 5s));
  const std::lock_guard lock(mutex);
  for (std::size_t i = 0; i < seqs.size(); ++i) EXPECT_EQ(seqs[i], i);
  // Never early; late only by scheduling (the precision is a benchmark's figure): the bound
  // is generous, a loaded 2-core machine once delivered one sample 101 ms late.
  EXPECT_GE(*std::min_element(added_ms.begin(), added_ms.end()), 200.0);
  EXPECT_LT(*std::max_element(added_ms.begin(), added_ms.end()), 1200.0);
  const auto stats = reader.delay_stats();
  ASSERT_TRUE(stats.has_value());
  EXPECT_EQ(stats->released, 100u);
}

TEST(DelayProfile, DropRatioOneDeliversNothing) {
  TestDomain domain;
  const std::string qos = profile_with(
      "<property><name>teleop.delay.drop_ratio</name><value>1</value></property>");
  dds::Participant participant({domain.id(), qos, "delay-test"});
  std::atomic<int> received{0};
  dds::Reader<HandCommandPubSubType> reader(
      participant, dds::kHandCommand,
      [&](const HandCommand&, const dds::SampleMeta&) { ++received; });
  dds::Writer<HandCommandPubSubType> writer(participant, dds::kHandCommand);
  ASSERT_TRUE(eventually([&] { return writer.matched() >= 1; }, 5s));
  for (int i = 0; i < 50; ++i) {
    HandCommand c;
    ASSERT_TRUE(writer.write(c));
  }
  ASSERT_TRUE(eventually([&] { return reader.delay_stats()->dropped == 50; }, 5s));
  EXPECT_EQ(received.load(), 0);
}

TEST(DelayProfile, BadPropertyIsRefusedNamingFileProfileAndProperty) {
  TestDomain domain;
  const std::string qos =
      profile_with("<property><name>teleop.delay.ms</name><value>soon</value></property>");
  dds::Participant participant({domain.id(), qos, "delay-test"});
  try {
    dds::Reader<HandCommandPubSubType> reader(participant, dds::kHandCommand,
                                              [](const HandCommand&, const dds::SampleMeta&) {});
    FAIL() << "a bad delay property was accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()),
              qos + ": data_reader profile teleop/hand/command: property teleop.delay.ms: got "
                    "'soon', expected a delay in ms in [0, 600000]");
  }
}

TEST(DelayedPipeline, HandStateLagsTheOperatorByOneSecondAndStaysOkUntilTheOperatorStops) {
  TestDomain domain;
  const std::string qos = source_dir() + "/config/qos/delay_1s.xml";
  const std::vector<std::string> common{"--domain", domain.str(), "--qos", qos};
  dds::Participant participant({domain.id(), qos, "delay-test"});
  std::mutex mutex;
  std::vector<double> latency_ms;  // first state of each applied command
  std::vector<std::pair<std::int64_t, HandStatus>> statuses;  // (receive time, status)
  std::uint64_t last_applied = ~0ULL;
  std::atomic<std::uint32_t> command_writers{0};
  dds::Reader<HandStatePubSubType> reader(
      participant, dds::kHandState,
      [&](const HandState& s, const dds::SampleMeta&) {
        const std::int64_t now = realtime_ns();
        command_writers = s.command_writers();
        const std::lock_guard lock(mutex);
        statuses.emplace_back(now, s.status());
        if (s.header().origin_stamp_ns() != 0 && s.applied_command_seq() != last_applied) {
          last_applied = s.applied_command_seq();
          latency_ms.push_back(static_cast<double>(now - s.header().origin_stamp_ns()) * 1e-6);
        }
      },
      dds::ReaderOptions{.apply_delay = false});

  Process sim("teleop-hand-sim", common);
  Process server("teleop-hand-server", common);
  Process mapper("teleop-mapper", common);
  ASSERT_TRUE(eventually([&] { return reader.matched() >= 1; }, 10s));
  ASSERT_TRUE(wait_until([&] { return command_writers >= 1; }, 10s,
                         "a hand state counting the mapper's command writer"))
      << mapper.stderr_text();
  auto glove_args = common;
  glove_args.insert(glove_args.end(), {"--duration", "3"});
  Process glove("teleop-glove", glove_args);
  ASSERT_EQ(glove.wait(15s), 0) << glove.stderr_text();
  const std::int64_t operator_done = realtime_ns();
  // The last commands arrive 1 s late; then stale (1 s delay + 200 ms timeout).
  const auto stale_after_end = [&] {
    std::size_t n = 0;
    const std::lock_guard lock(mutex);
    for (const auto& [t, status] : statuses) {
      n += t > operator_done + 1600 * kNsPerMs && status == HAND_STALE_COMMAND ? 1 : 0;
    }
    return n;
  };
  EXPECT_TRUE(wait_until([&] { return stale_after_end() > 10; }, 5s,
                         "more than 10 stale hand states 1.6 s after the operator stopped"));
  EXPECT_EQ(mapper.stop(2s), 0) << mapper.stderr_text();
  EXPECT_EQ(server.stop(2s), 0) << server.stderr_text();
  EXPECT_EQ(sim.stop(2s), 0) << sim.stderr_text();

  const std::lock_guard lock(mutex);
  ASSERT_GE(latency_ms.size(), 100u);
  std::sort(latency_ms.begin(), latency_ms.end());
  const double p50 = latency_ms[latency_ms.size() / 2];
  EXPECT_GE(p50, 1000.0);
  EXPECT_LT(p50, 1100.0);
  // While delayed commands flow the hand server reports OK, not STALE_COMMAND ...
  std::size_t ok = 0, stale_while_flowing = 0, stale_after = 0;
  for (const auto& [t, status] : statuses) {
    if (t < operator_done + 900 * kNsPerMs) {
      ok += status == HAND_OK ? 1 : 0;
      stale_while_flowing += status == HAND_STALE_COMMAND ? 1 : 0;
    } else if (t > operator_done + 1600 * kNsPerMs) {
      stale_after += status == HAND_STALE_COMMAND ? 1 : 0;
    }
  }
  EXPECT_GT(ok, 100u);
  EXPECT_EQ(stale_while_flowing, 0u);
  // ... and once the operator is gone (1 s delay + 200 ms timeout), STALE_COMMAND.
  EXPECT_GT(stale_after, 10u);
}

}  // namespace
}  // namespace teleop::testing
