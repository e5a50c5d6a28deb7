// The real executables over real Fast DDS on this machine: hand state follows glove input,
// arm state follows wrist input, origin stamps preserved, no gaps at 100 Hz. Parameterised
// over the shared-memory transport and UDPv4 only (both with data-sharing off, so the
// transport under test is the one that carries the samples), and the ROS 2 mode's wire types.

#include <gtest/gtest.h>

#include <atomic>
#include <iostream>
#include <map>
#include <mutex>
#include <thread>

#include "support/process.hpp"
#include "teleop/dds/participant.hpp"

namespace teleop::testing {
namespace {

using namespace std::chrono_literals;

/// Of the 400 samples of a 4 s run at 100 Hz, at least this many must flow end to end.
constexpr std::size_t kMinFlowing = 200;

struct Transport {
  const char* name;
  const char* qos_file;  // under config/qos/
};

void PrintTo(const Transport& t, std::ostream* os) { *os << t.name; }

std::string qos_path(const Transport& t) {
  return source_dir() + "/config/qos/" + t.qos_file;
}

/// Applied command seqs seen in states, in arrival order of first appearance, with origins.
struct StateLog {
  std::mutex mutex;
  std::vector<std::uint64_t> applied;            // first appearance order
  std::map<std::uint64_t, std::int64_t> origin;  // applied seq -> origin stamp
  std::size_t samples = 0;
  std::atomic<std::uint32_t> command_writers{0};  // of the latest state
  void add(std::uint64_t seq, std::int64_t origin_ns, std::uint32_t writers) {
    command_writers = writers;
    const std::lock_guard lock(mutex);
    ++samples;
    if (origin_ns == 0) return;  // nothing applied yet
    if (origin.emplace(seq, origin_ns).second) applied.push_back(seq);
  }
  bool carries(std::int64_t origin_ns) {
    const std::lock_guard lock(mutex);
    for (auto it = origin.rbegin(); it != origin.rend(); ++it) {
      if (it->second == origin_ns) return true;
    }
    return false;
  }
};

/// Whether a state carries the operator's last sample, seq `last_seq`, as this test's own
/// reader received it (`stamps`: stamp -> seq): the end of the stream went through.
bool last_sample_arrived(std::mutex& m, const std::map<std::int64_t, std::uint64_t>& stamps,
                         std::uint64_t last_seq, StateLog& states) {
  std::int64_t stamp = 0;
  {
    const std::lock_guard lock(m);
    if (stamps.empty() || stamps.rbegin()->second != last_seq) return false;
    stamp = stamps.rbegin()->first;
  }
  return states.carries(stamp);
}

/// Every applied command's origin is an operator sample's stamp: origin_stamp_ns travelled.
/// `stamps` (stamp -> seq) are the operator samples this test's own reader received, from the
/// first it saw (the mapper may match the operator before this reader does: origins earlier
/// than that are skipped). That reader is one more subscriber and may itself miss a sample the
/// mapper got (the writer's history of 20 outlived on a stalled 2-core machine). An origin it
/// never saw is accepted only inside a gap of its seqs, and no more of them than the gap's
/// size: an origin from anywhere else (another operator, a garbled stamp) fails the test.
/// Returns how many origins were checked.
std::size_t check_origins(const std::map<std::int64_t, std::uint64_t>& stamps,
                          const std::map<std::uint64_t, std::int64_t>& origins,
                          const std::string& what) {
  if (stamps.empty()) {
    ADD_FAILURE() << "this test's reader received no " << what << " sample";
    return 0;
  }
  std::map<std::int64_t, std::uint64_t> unexplained;  // gap's upper stamp -> origins left
  for (auto it = std::next(stamps.begin()); it != stamps.end(); ++it) {
    const auto prev = std::prev(it);
    if (it->second > prev->second + 1) unexplained[it->first] = it->second - prev->second - 1;
  }
  std::size_t checked = 0, in_gaps = 0;
  for (const auto& [seq, origin] : origins) {
    if (origin < stamps.begin()->first) continue;
    ++checked;
    if (stamps.count(origin)) continue;
    // The received stamp just above the origin closes the gap the origin lies in, if any.
    const auto above = stamps.upper_bound(origin);
    const auto gap = above == stamps.end() ? unexplained.end() : unexplained.find(above->first);
    if (gap != unexplained.end() && gap->second > 0) {
      --gap->second;
      ++in_gaps;
      continue;
    }
    ADD_FAILURE() << "command " << seq << " has origin " << origin << ", which no " << what
                  << " sample carried";
  }
  if (in_gaps > 0) {
    ::testing::Test::RecordProperty("origins_in_reader_gaps", static_cast<int>(in_gaps));
    std::cerr << in_gaps << " origins fell in gaps of this test's own " << what << " reader\n";
  }
  return checked;
}

class PipelineTest : public ::testing::TestWithParam<Transport> {};

TEST_P(PipelineTest, HandStateFollowsGloveWithOriginStampsAndNoGaps) {
  TestDomain domain;
  const std::vector<std::string> common{"--domain", domain.str(), "--qos", qos_path(GetParam())};
  const auto with = [&](std::vector<std::string> extra) {
    extra.insert(extra.end(), common.begin(), common.end());
    return extra;
  };

  dds::Participant participant({domain.id(), qos_path(GetParam()), "pipeline-test"});
  std::mutex glove_mutex;
  std::map<std::int64_t, std::uint64_t> glove_stamps;  // stamp -> seq
  dds::Reader<GloveSamplePubSubType> glove_reader(
      participant, dds::kGlove, [&](const GloveSample& s, const dds::SampleMeta&) {
        const std::lock_guard lock(glove_mutex);
        glove_stamps.emplace(s.header().stamp_ns(), s.header().seq());
      });
  StateLog states;
  std::mutex joints_mutex;
  std::size_t bad_joint_vectors = 0;
  dds::Reader<HandStatePubSubType> state_reader(
      participant, dds::kHandState, [&](const HandState& s, const dds::SampleMeta&) {
        states.add(s.applied_command_seq(), s.header().origin_stamp_ns(), s.command_writers());
        const std::lock_guard lock(joints_mutex);
        if (s.joints().size() != 13) ++bad_joint_vectors;
      });

  Process sim("teleop-hand-sim", with({}));
  Process server("teleop-hand-server", with({}));
  Process mapper("teleop-mapper", with({}));
  ASSERT_TRUE(eventually([&] { return state_reader.matched() >= 1; }, 10s))
      << "the hand server's state writer never matched";
  ASSERT_TRUE(wait_until([&] { return states.command_writers >= 1; }, 10s,
                         "a hand state counting the mapper's command writer"))
      << mapper.stderr_text();
  Process glove("teleop-glove", with({"--rate", "100", "--duration", "4"}));

  ASSERT_EQ(glove.wait(15s), 0) << glove.stderr_text();
  const auto published = published_samples(glove.stderr_text());
  ASSERT_TRUE(published && *published > 0) << glove.stderr_text();
  EXPECT_TRUE(wait_until(
      [&] { return last_sample_arrived(glove_mutex, glove_stamps, *published - 1, states); }, 5s,
      "a hand state carrying the glove's last sample (seq " + std::to_string(*published - 1) +
          ")"));
  EXPECT_EQ(mapper.stop(2s), 0) << mapper.stderr_text();
  EXPECT_EQ(server.stop(2s), 0) << server.stderr_text();
  EXPECT_EQ(sim.stop(2s), 0) << sim.stderr_text();

  const std::lock_guard lock(states.mutex);
  const std::lock_guard glock(glove_mutex);
  // 400 samples published. Discovery of the new glove participant may cost the first
  // second or so on a loaded machine (start-up time is a benchmark's figure, not a test's).
  EXPECT_GE(glove_stamps.size(), kMinFlowing);
  ASSERT_GE(states.applied.size(), kMinFlowing) << "hand states carried too few commands";
  const std::size_t matched_origins = check_origins(glove_stamps, states.origin, "glove");
  EXPECT_GE(matched_origins, kMinFlowing);
  // Once the stream flows, no command is missing and none is out of order.
  for (std::size_t i = 1; i < states.applied.size(); ++i) {
    ASSERT_EQ(states.applied[i], states.applied[i - 1] + 1) << "gap after command "
                                                            << states.applied[i - 1];
  }
  EXPECT_EQ(bad_joint_vectors, 0u);
}

TEST_P(PipelineTest, ArmStateFollowsWristWithOriginStampsAndNoGaps) {
  TestDomain domain;
  const std::vector<std::string> common{"--domain", domain.str(), "--qos", qos_path(GetParam())};
  const auto with = [&](std::vector<std::string> extra) {
    extra.insert(extra.end(), common.begin(), common.end());
    return extra;
  };

  dds::Participant participant({domain.id(), qos_path(GetParam()), "pipeline-test"});
  std::mutex wrist_mutex;
  std::map<std::int64_t, std::uint64_t> wrist_stamps;  // stamp -> seq
  dds::Reader<WristPosePubSubType> wrist_reader(
      participant, dds::kWrist, [&](const WristPose& s, const dds::SampleMeta&) {
        const std::lock_guard lock(wrist_mutex);
        wrist_stamps.emplace(s.header().stamp_ns(), s.header().seq());
      });
  StateLog states;
  dds::Reader<ArmStatePubSubType> state_reader(
      participant, dds::kArmState, [&](const ArmState& s, const dds::SampleMeta&) {
        states.add(s.applied_command_seq(), s.header().origin_stamp_ns(), s.command_writers());
      });

  Process server("teleop-arm-server", with({}));
  Process mapper("teleop-mapper", with({}));
  ASSERT_TRUE(eventually([&] { return state_reader.matched() >= 1; }, 10s));
  ASSERT_TRUE(wait_until([&] { return states.command_writers >= 1; }, 10s,
                         "an arm state counting the mapper's command writer"))
      << mapper.stderr_text();
  Process tracker("teleop-tracker", with({"--rate", "100", "--duration", "4"}));

  ASSERT_EQ(tracker.wait(15s), 0) << tracker.stderr_text();
  const auto published = published_samples(tracker.stderr_text());
  ASSERT_TRUE(published && *published > 0) << tracker.stderr_text();
  EXPECT_TRUE(wait_until(
      [&] { return last_sample_arrived(wrist_mutex, wrist_stamps, *published - 1, states); }, 5s,
      "an arm state carrying the wrist's last sample (seq " + std::to_string(*published - 1) +
          ")"));
  EXPECT_EQ(mapper.stop(2s), 0) << mapper.stderr_text();
  EXPECT_EQ(server.stop(2s), 0) << server.stderr_text();

  const std::lock_guard lock(states.mutex);
  const std::lock_guard wlock(wrist_mutex);
  EXPECT_GE(wrist_stamps.size(), kMinFlowing);
  ASSERT_GE(states.applied.size(), kMinFlowing);
  ASSERT_FALSE(wrist_stamps.empty());
  const std::size_t matched_origins = check_origins(wrist_stamps, states.origin, "wrist");
  EXPECT_GE(matched_origins, kMinFlowing);
  for (std::size_t i = 1; i < states.applied.size(); ++i) {
    ASSERT_EQ(states.applied[i], states.applied[i - 1] + 1)
        << "gap after arm command " << states.applied[i - 1];
  }
}

INSTANTIATE_TEST_SUITE_P(Transports, PipelineTest,
                         ::testing::Values(Transport{"SharedMemory", "shm_only.xml"},
                                           Transport{"UDPv4", "udp_only.xml"},
                                           // Every component in the ROS 2 mode (docs/ros2.md).
                                           Transport{"Ros2", "ros2.xml"}),
                         [](const auto& param_info) { return std::string(param_info.param.name); });

}  // namespace
}  // namespace teleop::testing
