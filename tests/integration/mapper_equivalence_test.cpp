// teleop-mapper (live, over DDS) and teleop-map (offline, over a CSV) give the same commands
// for the same glove samples. Both run the one teleop::pipeline::HandPipeline (its unit test
// checks it against the mapping libraries); this test checks the two executables end to
// end: the glove's model and stamp reach the pipeline, the command's mode, grasp type, α,
// progress and joints reach the topic and the CSV, for every mapping.

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include "support/process.hpp"
#include "teleop/core/time.hpp"
#include "teleop/dds/participant.hpp"
#include "teleop/mapping/sah.hpp"
#include "teleop/synthetic/synthetic_gesture.hpp"
#include "teleop/synthetic/synthetic_glove.hpp"

namespace teleop::testing {
namespace {

using namespace std::chrono_literals;

struct Command {
  std::string mode;
  int gt = 0;
  std::array<double, 9> alpha{};
  double progress = 0;
  std::vector<double> joints;
};

class MapperAndMap : public ::testing::TestWithParam<const char*> {};

TEST_P(MapperAndMap, GiveTheSameCommandsForTheSameGloveSamples) {
  const std::string mapping = GetParam();
  TestDomain domain;
  dds::Participant participant({domain.id(), "", "equivalence-test"});
  std::mutex mutex;
  std::map<std::int64_t, Command> live;  // by origin stamp
  dds::Reader<HandCommandPubSubType> reader(
      participant, dds::kHandCommand, [&](const HandCommand& c, const dds::SampleMeta&) {
        Command out;
        out.mode = c.mode() == MODE_POSE      ? "pose"
                   : c.mode() == MODE_JOINT   ? "joint"
                   : c.mode() == MODE_GESTURE ? "gesture"
                                              : "direct";
        out.gt = c.grasp_type();
        out.alpha = c.alpha();
        out.progress = c.progress();
        out.joints.assign(c.joints().begin(), c.joints().end());
        const std::lock_guard lock(mutex);
        live.emplace(c.header().origin_stamp_ns(), out);
      });
  dds::Writer<GloveSamplePubSubType> writer(participant, dds::kGlove);
  Process mapper("teleop-mapper", {"--domain", domain.str(), "--mapping", mapping});
  ASSERT_TRUE(eventually([&] { return reader.matched() >= 1 && writer.matched() >= 1; }, 10s));

  // Paper 1: the synthetic operator's whole script (free motion and the nine grasps); paper 2:
  // the gesture operator's three gestures in turn; 100 Hz stamps.
  const bool paper2 = mapping == "gesture" || mapping == "direct";
  const int channels = paper2 ? 20 : 22;
  const std::size_t joints = paper2 ? 12 : 13;
  synthetic::SyntheticGloveConfig cfg;
  cfg.free_motion_s = 1.0;
  cfg.grasp_s = 1.0;
  synthetic::SyntheticGlove glove(cfg);
  synthetic::GestureScriptConfig gcfg;
  gcfg.close_s = 1.0;
  gcfg.hold_s = 0.5;
  gcfg.open_s = 1.0;
  gcfg.rest_s = 0.3;
  synthetic::GestureScript gesture(gcfg);
  const std::string csv = temp_path("glove.csv");
  std::ofstream in(csv);
  in.precision(17);
  in << "stamp_ns";
  for (int c = 0; c < channels; ++c) in << ",v" << c;
  in << "\n";
  const std::int64_t t0 = realtime_ns();
  constexpr int kSamples = 1000;
  for (int i = 0; i < kSamples; ++i) {
    const std::int64_t stamp = t0 + i * 10 * kNsPerMs;
    std::vector<double> raw;
    if (paper2) {
      const auto g = gesture.sample(i * 0.01);
      raw.assign(g.angles.begin(), g.angles.end());
    } else {
      raw = glove.sample(i * 0.01);
    }
    GloveSample s;
    s.header().seq(static_cast<std::uint64_t>(i));
    s.header().stamp_ns(stamp);
    s.header().origin_stamp_ns(stamp);
    s.model(paper2 ? GLOVE_JOINT_ANGLES20 : GLOVE_CYBERGLOVE_RAW22);
    s.values(raw);
    s.performed(-1);
    ASSERT_TRUE(writer.write(s));
    // The first sample acknowledged: the mapper's reader has matched this writer too (a
    // match is seen on each side on its own), and the stream may go.
    if (i == 0) {
      ASSERT_TRUE(writer.wait_for_acknowledgments(scaled(10s).count() * kNsPerMs))
          << "the mapper never acknowledged the first glove sample: " << mapper.stderr_text();
    }
    in << stamp;
    for (double v : raw) in << "," << v;
    in << "\n";
    // Not a wait: the samples' pace, well within the mapper's: nothing overwritten.
    std::this_thread::sleep_for(2ms);
  }
  in.close();
  const std::int64_t last = t0 + (kSamples - 1) * 10 * kNsPerMs;
  ASSERT_TRUE(eventually([&] {
    const std::lock_guard lock(mutex);
    return live.count(last) == 1;
  }, 10s)) << "the mapper published " << live.size() << " of " << kSamples << " commands";
  // The mapper maps every sample (its state is teleop-map's), but a command it publishes
  // before its writer has matched this reader is not delivered: each side of a topic sees the
  // match on its own, and only the glove's side can be waited for. So the first few commands
  // may be missing, never one after the first delivered (a CI run lost the first of 1000).
  std::int64_t first_live = 0;
  {
    const std::lock_guard lock(mutex);
    ASSERT_FALSE(live.empty());
    first_live = live.begin()->first;
    const auto leading = (first_live - t0) / (10 * kNsPerMs);
    EXPECT_LE(leading, 10) << "the first " << leading << " commands never came";
    EXPECT_EQ(live.size(), static_cast<std::size_t>(kSamples - leading))
        << "a command is missing after the first delivered one";
  }
  EXPECT_EQ(mapper.stop(2s), 0);

  const std::string out = temp_path("commands.csv");
  Process map("teleop-map", {"--mapping", mapping, "--in", csv, "--out", out});
  ASSERT_EQ(map.wait(30s), 0) << map.stderr_text();
  std::ifstream file(out);
  std::string line;
  std::getline(file, line);  // header
  int rows = 0, pose_rows = 0;
  std::set<int> gestures;
  while (std::getline(file, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
    ASSERT_EQ(f.size(), 13u + joints);
    const std::int64_t stamp = std::stoll(f[0]);
    const std::lock_guard lock(mutex);
    if (stamp < first_live) {  // published before the writer matched (above)
      ++rows;
      continue;
    }
    ASSERT_TRUE(live.count(stamp)) << "no live command for " << stamp;
    const Command& c = live.at(stamp);
    EXPECT_EQ(f[1], c.mode) << "row " << rows;
    EXPECT_EQ(std::stoi(f[2]), c.gt) << "row " << rows;
    for (int a = 0; a < 9; ++a) EXPECT_EQ(std::stod(f[3 + a]), c.alpha[a]) << "row " << rows;
    EXPECT_EQ(std::stod(f[12]), c.progress) << "row " << rows;
    ASSERT_EQ(c.joints.size(), joints);
    for (std::size_t j = 0; j < joints; ++j) {
      EXPECT_EQ(std::stod(f[13 + j]), c.joints[j]) << "row " << rows;
    }
    gestures.insert(c.gt);
    pose_rows += f[1] == "pose" ? 1 : 0;
    ++rows;
  }
  EXPECT_EQ(rows, kSamples);
  if (mapping == "fuzzy" || mapping == "hybrid") {
    EXPECT_GT(pose_rows, 100) << "the script's grasps never reached pose mode";
  }
  if (mapping == "gesture") {
    EXPECT_EQ(gestures, (std::set<int>{1, 2, 3})) << "not every gesture was recognised";
  }
}

INSTANTIATE_TEST_SUITE_P(Mappings, MapperAndMap,
                         ::testing::Values("joint", "fuzzy", "hybrid", "gesture", "direct"));

// Garbage on teleop/glove (not-a-number, infinite, too few values, another glove model)
// gives no hand command: the mapper neither moves the hand on it nor stops mapping.
class MapperOnTheWire : public ::testing::TestWithParam<const char*> {};

TEST_P(MapperOnTheWire, GivesNoCommandForAGloveSampleItCannotMapAndGoesOn) {
  const std::string mapping = GetParam();
  const bool paper2 = mapping == "gesture" || mapping == "direct";
  TestDomain domain;
  dds::Participant participant({domain.id(), "", "mapper-wire-test"});
  std::mutex mutex;
  std::map<std::int64_t, std::vector<double>> commands;  // joints by origin stamp
  dds::Reader<HandCommandPubSubType> reader(
      participant, dds::kHandCommand, [&](const HandCommand& c, const dds::SampleMeta&) {
        const std::lock_guard lock(mutex);
        commands.emplace(c.header().origin_stamp_ns(),
                         std::vector<double>(c.joints().begin(), c.joints().end()));
      });
  dds::Writer<GloveSamplePubSubType> writer(participant, dds::kGlove);
  Process mapper("teleop-mapper", {"--domain", domain.str(), "--mapping", mapping});
  ASSERT_TRUE(eventually([&] { return reader.matched() >= 1 && writer.matched() >= 1; }, 10s));

  synthetic::SyntheticGlove glove(synthetic::SyntheticGloveConfig{});
  synthetic::GestureScript gesture(synthetic::GestureScriptConfig{});
  const auto good = [&](double t) {
    if (!paper2) return glove.sample(t);
    const auto g = gesture.sample(t);
    return std::vector<double>(g.angles.begin(), g.angles.end());
  };
  const GloveModel model = paper2 ? GLOVE_JOINT_ANGLES20 : GLOVE_CYBERGLOVE_RAW22;
  const GloveModel other = paper2 ? GLOVE_CYBERGLOVE_RAW22 : GLOVE_JOINT_ANGLES20;
  std::uint64_t seq = 0;
  const std::int64_t t0 = realtime_ns();
  std::vector<std::int64_t> sent_good, sent_bad;
  const auto send = [&](GloveModel m, const std::vector<double>& values, bool is_good) {
    GloveSample s;
    const std::int64_t stamp = t0 + static_cast<std::int64_t>(seq) * 10 * kNsPerMs;
    s.header().seq(seq++);
    s.header().stamp_ns(stamp);
    s.header().origin_stamp_ns(stamp);
    s.model(m);
    s.values(values);
    s.performed(-1);
    ASSERT_TRUE(writer.write(s));
    // The first sample acknowledged: the mapper's reader has matched this writer too.
    if (seq == 1) {
      ASSERT_TRUE(writer.wait_for_acknowledgments(scaled(10s).count() * kNsPerMs))
          << "the mapper never acknowledged the first glove sample: " << mapper.stderr_text();
    }
    (is_good ? sent_good : sent_bad).push_back(stamp);
    std::this_thread::sleep_for(5ms);  // not a wait: the samples' pace
  };
  // Good samples until one's command comes back: the mapper's command writer has matched this
  // reader too (each side sees a match on its own; a command published before it would be
  // lost, and read here as "no command for a well-formed sample"). Not counted below.
  ASSERT_TRUE(eventually([&] {
    send(model, good(0.0), true);
    sent_good.pop_back();
    const std::lock_guard lock(mutex);
    return !commands.empty();
  }, scaled(10s))) << "the mapper published no command for good samples: " << mapper.stderr_text();
  {
    const std::lock_guard lock(mutex);
    commands.clear();
  }
  // Channels the mapping reads (paper 1's ignores the glove channels the SAH hand has no
  // joint for, docs/mapping.md; paper 2's reads all 20 angles).
  const mapping::GloveLayout layout;
  const std::size_t nan_at = paper2 ? 3 : layout.index_proximal;
  const std::size_t inf_at = paper2 ? 19 : layout.ring_medium;
  const std::size_t minus_inf_at = paper2 ? 0 : layout.thumb_base;
  for (int round = 0; round < 5; ++round) {
    const double t = round * 0.3;
    send(model, good(t), true);
    std::vector<double> v = good(t);
    v[nan_at] = std::numeric_limits<double>::quiet_NaN();
    send(model, v, false);
    v = good(t);
    v[inf_at] = std::numeric_limits<double>::infinity();
    send(model, v, false);
    v = good(t);
    v[minus_inf_at] = -std::numeric_limits<double>::infinity();
    send(model, v, false);
    v = good(t);
    v.resize(5);
    send(model, v, false);
    send(model, {}, false);
    v = good(t);
    v.resize(paper2 ? 22 : 20, 0.5);
    send(other, v, false);
    send(model, good(t + 0.1), true);
  }
  ASSERT_TRUE(eventually([&] {
    const std::lock_guard lock(mutex);
    return commands.count(sent_good.back()) == 1;
  }, 10s)) << "the mapper stopped mapping after the garbage: " << mapper.stderr_text();
  EXPECT_TRUE(mapper.running());
  const std::lock_guard lock(mutex);
  for (const std::int64_t stamp : sent_good) {
    EXPECT_EQ(commands.count(stamp), 1u) << "no command for a well-formed sample";
  }
  for (const std::int64_t stamp : sent_bad) {
    EXPECT_EQ(commands.count(stamp), 0u) << "a command from a sample the mapper cannot map";
  }
  for (const auto& [stamp, joints] : commands) {
    for (const double j : joints) EXPECT_TRUE(std::isfinite(j)) << "origin " << stamp;
  }
  EXPECT_EQ(mapper.stop(2s), 0) << mapper.stderr_text();
}

INSTANTIATE_TEST_SUITE_P(Mappings, MapperOnTheWire,
                         ::testing::Values("joint", "fuzzy", "hybrid", "gesture", "direct"));

}  // namespace
}  // namespace teleop::testing
