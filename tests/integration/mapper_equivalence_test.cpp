// teleop-mapper (live, over DDS) and teleop-map (offline, over a CSV) give the same commands
// for the same glove samples: the same mapping code, timed by the samples' stamps.

#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

#include "support/process.hpp"
#include "teleop/core/time.hpp"
#include "teleop/dds/participant.hpp"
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
        out.mode = c.mode() == MODE_POSE ? "pose" : c.mode() == MODE_JOINT ? "joint" : "other";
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
  std::this_thread::sleep_for(300ms);

  // The synthetic operator's whole script (free motion and the nine grasps), 100 Hz stamps.
  synthetic::SyntheticGloveConfig cfg;
  cfg.free_motion_s = 1.0;
  cfg.grasp_s = 1.0;
  synthetic::SyntheticGlove glove(cfg);
  const std::string csv = temp_path("glove.csv");
  std::ofstream in(csv);
  in.precision(17);
  in << "stamp_ns";
  for (int c = 0; c < 22; ++c) in << ",v" << c;
  in << "\n";
  const std::int64_t t0 = realtime_ns();
  constexpr int kSamples = 1000;
  for (int i = 0; i < kSamples; ++i) {
    const std::int64_t stamp = t0 + i * 10 * kNsPerMs;
    const std::vector<double> raw = glove.sample(i * 0.01);
    GloveSample s;
    s.header().seq(static_cast<std::uint64_t>(i));
    s.header().stamp_ns(stamp);
    s.header().origin_stamp_ns(stamp);
    s.model(GLOVE_CYBERGLOVE_RAW22);
    s.values(raw);
    s.performed(-1);
    ASSERT_TRUE(writer.write(s));
    in << stamp;
    for (double v : raw) in << "," << v;
    in << "\n";
    std::this_thread::sleep_for(2ms);  // well within the mapper's pace: nothing overwritten
  }
  in.close();
  ASSERT_TRUE(eventually([&] {
    const std::lock_guard lock(mutex);
    return live.size() == kSamples;
  }, 10s)) << "the mapper published " << live.size() << " of " << kSamples << " commands";
  EXPECT_EQ(mapper.stop(2s), 0);

  const std::string out = temp_path("commands.csv");
  Process map("teleop-map", {"--mapping", mapping, "--in", csv, "--out", out});
  ASSERT_EQ(map.wait(30s), 0) << map.stderr_text();
  std::ifstream file(out);
  std::string line;
  std::getline(file, line);  // header
  int rows = 0, pose_rows = 0;
  while (std::getline(file, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
    ASSERT_EQ(f.size(), 26u);
    const std::int64_t stamp = std::stoll(f[0]);
    const std::lock_guard lock(mutex);
    ASSERT_TRUE(live.count(stamp)) << "no live command for " << stamp;
    const Command& c = live.at(stamp);
    EXPECT_EQ(f[1], c.mode) << "row " << rows;
    EXPECT_EQ(std::stoi(f[2]), c.gt) << "row " << rows;
    for (int a = 0; a < 9; ++a) EXPECT_EQ(std::stod(f[3 + a]), c.alpha[a]) << "row " << rows;
    EXPECT_EQ(std::stod(f[12]), c.progress) << "row " << rows;
    ASSERT_EQ(c.joints.size(), 13u);
    for (int j = 0; j < 13; ++j) EXPECT_EQ(std::stod(f[13 + j]), c.joints[j]) << "row " << rows;
    pose_rows += f[1] == "pose" ? 1 : 0;
    ++rows;
  }
  EXPECT_EQ(rows, kSamples);
  if (mapping != "joint") {
    EXPECT_GT(pose_rows, 100) << "the script's grasps never reached pose mode";
  }
}

INSTANTIATE_TEST_SUITE_P(Mappings, MapperAndMap, ::testing::Values("joint", "fuzzy", "hybrid"));

}  // namespace
}  // namespace teleop::testing
