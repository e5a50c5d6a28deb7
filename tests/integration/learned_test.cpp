// Paper 2 end to end: teleop-train reproduces the shipped models byte for byte and is
// deterministic; teleop-eval writes its tables, CSV and plot; teleop-map and the live
// teleop-mapper run the gesture and direct mappings (the same results as the library), and
// refuse a corrupt model file with a clear message.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include "support/process.hpp"
#include "teleop/config/mapping_config.hpp"
#include "teleop/dds/participant.hpp"
#include "teleop/evaluation/evaluation.hpp"
#include "teleop/gesture/direct.hpp"
#include "teleop/gesture/training.hpp"
#include "teleop/gesture/gesture.hpp"
#include "teleop/synthetic/synthetic_gesture.hpp"

namespace teleop::testing {
namespace {

using namespace std::chrono_literals;

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> f;
  std::stringstream s(line);
  for (std::string x; std::getline(s, x, ',');) f.push_back(x);
  return f;
}

std::string adapt_config() { return source_dir() + "/config/mapping/adapt_manus.yaml"; }

TEST(TeleopTrain, ReproducesTheShippedModelsByteForByte) {
  const std::string dir = temp_path("models");
  Process train("teleop-train", {"--seed", "42", "--out-dir", dir});
  ASSERT_EQ(train.wait(scaled(540s)), 0) << train.stderr_text();
  for (const char* f : {"gesture_manus.model", "direct_manus.model"}) {
    const std::string shipped = slurp(source_dir() + "/config/models/" + f);
    ASSERT_FALSE(shipped.empty()) << f;
    EXPECT_TRUE(slurp(dir + "/" + f) == shipped)
        << f << " differs from config/models/" << f << ": rerun teleop-train --seed 42 "
        << "--out-dir config/models";
  }
}

TEST(TeleopTrain, SameSeedSameBytesOtherSeedOtherModel) {
  const auto train = [](const std::string& seed, const std::string& dir) {
    Process p("teleop-train", {"--seed", seed, "--models", "gesture", "--out-dir", dir,
                               "--classifier-samples", "300"});
    EXPECT_EQ(p.wait(scaled(120s)), 0) << p.stderr_text();
    return slurp(dir + "/gesture_manus.model");
  };
  const std::string a = train("5", temp_path("a"));
  EXPECT_FALSE(a.empty());
  EXPECT_EQ(a, train("5", temp_path("b")));
  EXPECT_NE(a, train("6", temp_path("c")));
}

// --stop-rule reaches the training: the model file is the library's under paper 2's rule read
// as no-improvement, every network stopped by it before the 1000-epoch cap, and the file differs
// from the shipped one (rule change, which never fires at lr 0.008: docs/evaluation.md).
TEST(TeleopTrain, StopRuleNoImprovementStopsEveryNetworkEarly) {
  const std::string dir = temp_path("stop_rule");
  Process train("teleop-train", {"--seed", "42", "--models", "direct", "--stop-rule",
                                 "no-improvement", "--out-dir", dir});
  ASSERT_EQ(train.wait(scaled(240s)), 0) << train.stderr_text();

  synthetic::GestureOperatorConfig c;  // teleop-train's third SIMULATED expert (direct pairs)
  c.seed = evaluation::training_operator_seed(42, 3);
  c.hand = synthetic::kExpertHand;
  c.style_rad = 0.0;
  synthetic::GestureOperator op(c);
  const synthetic::DirectDataSet dd = synthetic::direct_data(op, 250);
  const auto matrix = [](const auto& rows) {
    Eigen::MatrixXd m(static_cast<Eigen::Index>(rows.size()),
                      static_cast<Eigen::Index>(rows[0].size()));
    for (std::size_t i = 0; i < rows.size(); ++i) {
      for (std::size_t j = 0; j < rows[i].size(); ++j) {
        m(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = rows[i][j];
      }
    }
    return m;
  };
  learning::MlpConfig mlp;
  mlp.stop_rule = learning::StopRule::kNoImprovement;
  std::vector<learning::MlpTrainReport> reports;
  const gesture::DirectModel model = gesture::train_direct_model(
      matrix(dd.x), matrix(dd.y), config::load_mapping_config("").learned.groups, mlp, &reports);
  ASSERT_FALSE(reports.empty());
  for (const learning::MlpTrainReport& r : reports) {
    EXPECT_TRUE(r.converged) << r.epochs << " epochs";
    EXPECT_LT(r.epochs, mlp.max_epochs);
  }
  const std::string written = slurp(dir + "/direct_manus.model");
  EXPECT_TRUE(written == gesture::direct_model_text(model))
      << "teleop-train --stop-rule no-improvement wrote another model than the library trains";
  EXPECT_FALSE(written == slurp(source_dir() + "/config/models/direct_manus.model"));

  Process bad("teleop-train", {"--seed", "42", "--stop-rule", "sometimes", "--out-dir",
                               temp_path("stop_rule_bad")});
  EXPECT_EQ(bad.wait(scaled(30s)), 2);
  EXPECT_NE(bad.stderr_text().find("--stop-rule"), std::string::npos) << bad.stderr_text();
  EXPECT_FALSE(std::filesystem::exists(temp_path("stop_rule_bad") + "/direct_manus.model"));
}

TEST(TeleopEval, PrintsTheTablesAndWritesCsvAndPng) {
  const std::string dir = temp_path("eval");
  Process eval("teleop-eval", {"--out-dir", dir, "--repetitions", "2", "--samples", "21"});
  ASSERT_EQ(eval.wait(scaled(60s)), 0) << eval.stderr_text();
  const std::string out = eval.stdout_text();
  EXPECT_NE(out.find("Classification accuracy (%) against progress"), std::string::npos) << out;
  EXPECT_NE(out.find("semi-power  direct"), std::string::npos) << out;
  EXPECT_NE(out.find("precision   gesture"), std::string::npos) << out;

  const auto acc = lines_of(slurp(dir + "/classification_accuracy.csv"));
  ASSERT_EQ(acc.size(), 11u);  // header + 10 bins
  EXPECT_EQ(acc[0], "progress_bin_lo,progress_bin_hi,tester1,tester2,tester3,tester4,tester5,all");
  for (std::size_t i = 1; i < acc.size(); ++i) {
    const auto f = split(acc[i]);
    ASSERT_EQ(f.size(), 8u) << acc[i];
    for (std::size_t c = 2; c < f.size(); ++c) {
      const double v = std::stod(f[c]);
      EXPECT_GE(v, 0.0);
      EXPECT_LE(v, 100.0);
    }
  }
  // Near the closed grasp every tester is classified right (the paper's finding, here on
  // SIMULATED testers).
  EXPECT_EQ(split(acc.back())[7], "100.00");

  EXPECT_NE(out.find("Confusion matrix"), std::string::npos) << out;
  EXPECT_NE(out.find("Progress error"), std::string::npos) << out;
  EXPECT_NE(out.find("Robot commands against the target"), std::string::npos) << out;
  const auto commands = lines_of(slurp(dir + "/command_error.csv"));
  ASSERT_EQ(commands.size(), 1u + 3 * 2 * 6);  // 3 gestures x 2 methods x (5 testers + spread)
  EXPECT_EQ(commands[0],
            "gesture,method,tester,length_cm,width_cm,error_rms_sweep,error_rms_closed,"
            "final_command_mean");
  // Against what the testers intended, neither method is exact by construction: the old
  // comparison with the gesture's own closed waypoint gave the gesture mapping 0.000.
  for (std::size_t i = 1; i < commands.size(); ++i) {
    const auto f = split(commands[i]);
    if (f[2] == "spread") continue;
    EXPECT_GT(std::stod(f[5]), 0.005) << commands[i];
  }
  const auto confusion = lines_of(slurp(dir + "/confusion.csv"));
  ASSERT_EQ(confusion.size(), 1u + 6 * 3);  // 5 testers and all, 3 performed gestures each
  EXPECT_EQ(confusion[0], "tester,performed,power,semi-power,precision");
  EXPECT_EQ(lines_of(slurp(dir + "/progress_error.csv")).size(), 1u + 3 * 6);

  const std::string png = slurp(dir + "/classification_accuracy.png");
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  EXPECT_FALSE(std::filesystem::exists(dir + "/classification_accuracy.png.tmp"));
}

std::vector<synthetic::GloveAngles> operator_samples(int n) {
  synthetic::GestureScriptConfig c;
  synthetic::GestureScript script(c);
  std::vector<synthetic::GloveAngles> out;
  for (int i = 0; i < n; ++i) out.push_back(script.sample(i * 0.05).angles);
  return out;
}

std::string write_angles_csv(const std::string& name,
                             const std::vector<synthetic::GloveAngles>& s) {
  const std::string path = temp_path(name);
  std::ofstream out(path);
  out << "stamp_ns";
  for (int c = 0; c < 20; ++c) out << ",v" << c;
  out << "\n";
  out.precision(17);
  for (std::size_t i = 0; i < s.size(); ++i) {
    out << 1000 + i;
    for (double v : s[i]) out << "," << v;
    out << "\n";
  }
  return path;
}

TEST(TeleopMap, GestureAndDirectWriteWhatTheLibraryComputes) {
  const auto samples = operator_samples(200);
  const std::string in = write_angles_csv("angles.csv", samples);
  const config::MappingConfig config = config::load_mapping_config(adapt_config());
  const gesture::GestureMapping gm(gesture::load_gesture_model(config.learned.gesture_model),
                                   config.learned.waypoints);
  const gesture::DirectMapping dm(gesture::load_direct_model(config.learned.direct_model),
                                  config.learned.groups);
  for (const std::string kind : {"gesture", "direct"}) {
    const std::string out = temp_path(kind + ".csv");
    Process map("teleop-map",
                {"--mapping", kind, "--config", adapt_config(), "--in", in, "--out", out});
    ASSERT_EQ(map.wait(scaled(30s)), 0) << map.stderr_text();
    const auto lines = lines_of(slurp(out));
    ASSERT_EQ(lines.size(), samples.size() + 1);
    EXPECT_EQ(split(lines[0]).size(), 1u + 2 + 9 + 1 + 12);
    EXPECT_EQ(split(lines[0]).back(), "j11");
    std::set<int> gestures;
    for (std::size_t i = 0; i < samples.size(); ++i) {
      const auto f = split(lines[i + 1]);
      ASSERT_EQ(f.size(), 25u);
      EXPECT_EQ(f[1], kind);
      const auto r = kind == "gesture" ? gm.map(samples[i]) : dm.map(samples[i]);
      ASSERT_TRUE(r);
      EXPECT_EQ(std::stoi(f[2]), r->gesture);
      gestures.insert(r->gesture);
      EXPECT_EQ(std::stod(f[12]), r->progress);
      for (std::size_t m = 0; m < 12; ++m) EXPECT_EQ(std::stod(f[13 + m]), r->motors[m]) << i;
    }
    if (kind == "gesture") {
      EXPECT_EQ(gestures, (std::set<int>{1, 2, 3}));
    }
  }
}

TEST(TeleopMap, RefusesACorruptModelWithItsNameAndWritesNothing) {
  const std::string model = temp_path("gesture.model");
  std::string text = slurp(source_dir() + "/config/models/gesture_manus.model");
  text.resize(text.size() / 2);
  std::ofstream(model) << text;
  const std::string cfg = temp_path("adapt.yaml");
  std::ofstream(cfg) << "gesture: {model: " << model << "}\n";
  const std::string in = write_angles_csv("angles.csv", operator_samples(5));
  const std::string out = temp_path("out.csv");
  Process map("teleop-map", {"--mapping", "gesture", "--config", cfg, "--in", in, "--out", out});
  EXPECT_EQ(map.wait(scaled(30s)), 2);
  EXPECT_NE(map.stderr_text().find(model + ": truncated"), std::string::npos) << map.stderr_text();
  EXPECT_FALSE(std::filesystem::exists(out));
  Process mapper("teleop-mapper", {"--mapping", "gesture", "--config", cfg});
  EXPECT_EQ(mapper.wait(scaled(30s)), 2);
  EXPECT_NE(mapper.stderr_text().find(model + ": truncated"), std::string::npos)
      << mapper.stderr_text();
}

class LiveMapper : public ::testing::TestWithParam<std::string> {};

TEST_P(LiveMapper, PublishesGestureProgressAndMotorCommandsOnHandCommand) {
  const std::string kind = GetParam();
  TestDomain domain;
  const config::MappingConfig config = config::load_mapping_config(adapt_config());
  const gesture::GestureMapping gm(gesture::load_gesture_model(config.learned.gesture_model),
                                   config.learned.waypoints);
  const gesture::DirectMapping dm(gesture::load_direct_model(config.learned.direct_model),
                                  config.learned.groups);
  dds::Participant participant({domain.id(), "", "learned-test"});
  std::mutex mutex;
  std::map<std::int64_t, std::vector<double>> gloves;  // stamp -> angles
  std::map<std::int64_t, HandCommand> commands;        // origin -> command
  dds::Reader<GloveSamplePubSubType> glove_reader(
      participant, dds::kGlove, [&](const GloveSample& s, const dds::SampleMeta&) {
        const std::lock_guard lock(mutex);
        gloves.emplace(s.header().stamp_ns(), s.values());
      });
  dds::Reader<HandCommandPubSubType> command_reader(
      participant, dds::kHandCommand, [&](const HandCommand& c, const dds::SampleMeta&) {
        const std::lock_guard lock(mutex);
        commands.emplace(c.header().origin_stamp_ns(), c);
      });
  Process mapper("teleop-mapper",
                 {"--domain", domain.str(), "--mapping", kind, "--config", adapt_config()});
  ASSERT_TRUE(eventually([&] { return command_reader.matched() >= 1; }, 10s))
      << mapper.stderr_text();
  Process glove("teleop-glove", {"--domain", domain.str(), "--operator", "gesture", "--rate", "100",
                                 "--duration", "5", "--wait-readers", "2"});
  ASSERT_EQ(glove.wait(scaled(30s)), 0) << glove.stderr_text();
  // The glove exits once its readers (this test's among them) acknowledged its samples: the
  // command of its last sample is what ends the stream.
  EXPECT_TRUE(wait_until(
      [&] {
        const std::lock_guard lock(mutex);
        return !gloves.empty() && commands.count(gloves.rbegin()->first) == 1;
      },
      5s, "the command of the glove's last sample"));
  EXPECT_EQ(mapper.stop(scaled(5s)), 0) << mapper.stderr_text();

  const std::lock_guard lock(mutex);
  std::size_t joined = 0;
  std::set<int> gestures;
  for (const auto& [origin, c] : commands) {
    EXPECT_EQ(c.mode(), kind == "gesture" ? MODE_GESTURE : MODE_DIRECT);
    ASSERT_EQ(c.joints().size(), 12u);
    for (const double j : c.joints()) {
      EXPECT_GE(j, 0.0);
      EXPECT_LE(j, 1.0);
    }
    EXPECT_GE(c.progress(), 0.0);
    EXPECT_LE(c.progress(), 1.0);
    gestures.insert(c.grasp_type());
    const auto g = gloves.find(origin);
    if (g == gloves.end()) continue;
    ++joined;
    const auto r = kind == "gesture" ? gm.map(g->second) : dm.map(g->second);
    ASSERT_TRUE(r);
    EXPECT_EQ(c.grasp_type(), r->gesture);
    EXPECT_EQ(c.progress(), r->progress);
    for (std::size_t m = 0; m < 12; ++m) EXPECT_EQ(c.joints()[m], r->motors[m]);
  }
  EXPECT_GE(joined, 200u) << "of " << commands.size() << " commands";
  if (kind == "gesture") {
    // 5 s of the script: power, then semi-power (the open hand at rest may read as any).
    EXPECT_TRUE(gestures.count(1) && gestures.count(2));
    EXPECT_TRUE(
        std::all_of(gestures.begin(), gestures.end(), [](int g) { return g >= 1 && g <= 3; }));
  } else {
    EXPECT_EQ(gestures, (std::set<int>{0}));
  }
}

INSTANTIATE_TEST_SUITE_P(Kinds, LiveMapper, ::testing::Values("gesture", "direct"));

}  // namespace
}  // namespace teleop::testing
