// Paper 2 on labelled data sets, end to end with the real executables: teleop-dataset writes
// three SIMULATED operators' data sets, teleop-train --data trains on them (the same bytes
// twice), teleop-eval --data runs leave-one-operator-out, and --train one expert evaluated on
// the others, and writes its tables, CSV and plot;
// bad data sets are refused with exit code 2 and the file named.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "support/process.hpp"
#include "teleop/gesture/direct.hpp"
#include "teleop/gesture/gesture.hpp"

namespace teleop::testing {
namespace {

using namespace std::chrono_literals;

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> f;
  std::stringstream s(line);
  for (std::string x; std::getline(s, x, ',');) f.push_back(x);
  if (!line.empty() && line.back() == ',') f.push_back("");
  return f;
}

/// A small SIMULATED data set of operator synthetic-SEED (3 motions of 10 samples per
/// gesture, 2 holds per gesture and level, 20 direct pairs).
std::string simulated(const std::string& name, int seed, const std::string& length,
                      const std::string& width) {
  const std::string dir = temp_path(name);
  Process p("teleop-dataset",
            {"simulate", "--out", dir, "--operator-seed", std::to_string(seed), "--hand-length",
             length, "--hand-width", width, "--classifier-repetitions", "3", "--classifier-samples",
             "30", "--progress-repetitions", "2", "--direct-pairs", "20", "--hold-samples", "3"});
  EXPECT_EQ(p.wait(scaled(30s)), 0) << p.stderr_text();
  return dir;
}

struct ThreeOperators {
  std::string a = simulated("op1", 1, "22.6", "12.3");
  std::string b = simulated("op2", 2, "18.3", "9.6");
  std::string c = simulated("op3", 3, "17.7", "10.9");
};

/// A copy of data set `dir` with `from` replaced by `to` in its file `file`.
std::string damaged(const std::string& dir, const std::string& name, const std::string& file,
                    const std::string& from, const std::string& to) {
  const std::string out = temp_path(name);
  std::filesystem::copy(dir, out);
  std::string text = slurp(out + "/" + file);
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  std::ofstream(out + "/" + file, std::ios::trunc) << text;
  return out;
}

TEST(TeleopDataset, WritesASimulatedDataSetThatInspectReads) {
  const std::string dir = simulated("one", 4, "20.4", "11.0");
  for (const char* f : {"manifest.yaml", "glove.csv", "labels.csv", "dataset.yaml"}) {
    EXPECT_TRUE(std::filesystem::exists(dir + "/" + f)) << f;
  }
  EXPECT_NE(slurp(dir + "/dataset.yaml").find("operator: synthetic-4\n"), std::string::npos);
  Process inspect("teleop-dataset", {"inspect", dir});
  ASSERT_EQ(inspect.wait(scaled(30s)), 0) << inspect.stderr_text();
  const std::string out = inspect.stdout_text();
  EXPECT_NE(out.find("synthetic-4"), std::string::npos) << out;
  EXPECT_NE(out.find(" 9 "), std::string::npos) << out;  // 9 classifier labels
  EXPECT_NE(out.find("  SIMULATED\n"), std::string::npos) << out;  // its notes say so
  const std::string unmarked = damaged(dir, "unmarked", "dataset.yaml", "notes: SIMULATED", "notes: recorded");
  Process inspect2("teleop-dataset", {"inspect", unmarked});
  ASSERT_EQ(inspect2.wait(scaled(30s)), 0) << inspect2.stderr_text();
  EXPECT_EQ(inspect2.stdout_text().find("SIMULATED"), std::string::npos) << inspect2.stdout_text();
}

TEST(TeleopTrainAndEval, TrainOnDataSetsAndLeaveOneOperatorOut) {
  const ThreeOperators ops;
  const std::vector<std::string> data{"--data", ops.a, ops.b, ops.c};
  const auto train = [&](const std::string& out) {
    std::vector<std::string> args = data;
    args.insert(args.end(), {"--out-dir", out, "--max-epochs", "20"});
    Process p("teleop-train", args);
    EXPECT_EQ(p.wait(scaled(60s)), 0) << p.stderr_text();
    return std::pair{slurp(out + "/gesture_manus.model"), slurp(out + "/direct_manus.model")};
  };
  const std::string models = temp_path("models");
  const auto first = train(models);
  EXPECT_EQ(first.first.rfind("teleop-model 1 gesture\n", 0), 0u);
  EXPECT_EQ(first.second.rfind("teleop-model 1 direct\n", 0), 0u);
  EXPECT_TRUE(first == train(temp_path("models2"))) << "the same data sets gave other bytes";
  // The files are models the mappings load.
  EXPECT_NO_THROW((void)gesture::load_gesture_model(models + "/gesture_manus.model"));
  EXPECT_NO_THROW((void)gesture::load_direct_model(models + "/direct_manus.model"));

  const std::string out_dir = temp_path("looo");
  std::vector<std::string> args = data;
  args.insert(args.end(), {"--out-dir", out_dir, "--max-epochs", "20"});
  Process eval("teleop-eval", args);
  ASSERT_EQ(eval.wait(scaled(60s)), 0) << eval.stderr_text();
  const std::string out = eval.stdout_text();
  EXPECT_NE(out.find("Leave-one-operator-out on 3 operators, 3 data sets"), std::string::npos)
      << out;
  EXPECT_NE(out.find("Confusion matrix"), std::string::npos) << out;
  EXPECT_NE(out.find("Progress error"), std::string::npos) << out;
  EXPECT_NE(out.find("holds         gesture"), std::string::npos) << out;

  const auto acc = lines_of(slurp(out_dir + "/looo_accuracy.csv"));
  ASSERT_EQ(acc.size(), 11u);
  EXPECT_EQ(acc[0], "progress_bin_lo,progress_bin_hi,synthetic-1,synthetic-2,synthetic-3,all");
  for (std::size_t i = 1; i < acc.size(); ++i) {
    const auto f = split(acc[i]);
    ASSERT_EQ(f.size(), 6u) << acc[i];
    for (std::size_t c = 2; c < f.size(); ++c) {
      EXPECT_GE(std::stod(f[c]), 0.0);
      EXPECT_LE(std::stod(f[c]), 100.0);
    }
  }
  // Every held-out operator is evaluated on its own 90 classifier samples.
  const auto confusion = lines_of(slurp(out_dir + "/looo_confusion.csv"));
  ASSERT_EQ(confusion.size(), 1u + 4 * 3);
  EXPECT_EQ(confusion[0], "operator,labelled,power,semi-power,precision");
  for (std::size_t op = 0; op < 3; ++op) {
    long sum = 0;
    for (std::size_t g = 0; g < 3; ++g) {
      const auto f = split(confusion[1 + 3 * op + g]);
      ASSERT_EQ(f.size(), 5u);
      EXPECT_EQ(f[0], "synthetic-" + std::to_string(op + 1));
      sum += std::stol(f[2]) + std::stol(f[3]) + std::stol(f[4]);
    }
    EXPECT_EQ(sum, 90) << "operator " << op + 1;
  }
  const auto commands = lines_of(slurp(out_dir + "/looo_commands.csv"));
  ASSERT_EQ(commands.size(), 1u + 4 * 4);
  EXPECT_EQ(commands[0], "operator,target,method,error_rms,samples");
  for (std::size_t i = 1; i < commands.size(); ++i) {
    const auto f = split(commands[i]);
    ASSERT_EQ(f.size(), 5u);
    EXPECT_GE(std::stod(f[3]), 0.0) << commands[i];
    EXPECT_LE(std::stod(f[3]), 1.0) << commands[i];
  }
  EXPECT_EQ(split(commands[1])[4], "108");  // holds of synthetic-1: 3 x 6 x 2 x 3 samples
  EXPECT_EQ(lines_of(slurp(out_dir + "/looo_progress_error.csv")).size(), 1u + 4 * 9);
  // Each fold's six networks ran to --max-epochs 20: the stop rule needs 20 still epochs after
  // the first, so it cannot fire before epoch 21.
  const auto stops = lines_of(slurp(out_dir + "/looo_stop_epochs.csv"));
  ASSERT_EQ(stops.size(), 1u + 3 * 6);
  for (std::size_t i = 1; i < stops.size(); ++i) {
    const auto f = split(stops[i]);
    ASSERT_EQ(f.size(), 5u) << stops[i];
    EXPECT_EQ(f[0], "synthetic-" + std::to_string((i - 1) / 6 + 1)) << stops[i];
    EXPECT_EQ(f[2] + "," + f[3], "20,cap") << stops[i];
  }
  const std::string png = slurp(out_dir + "/looo_accuracy.png");
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
}

TEST(TeleopEval, TrainOnOneExpertEvaluatesEachOtherOperatorAndSaysWhereEachNetworkStopped) {
  const ThreeOperators ops;
  const std::string out_dir = temp_path("one");
  Process eval("teleop-eval", {"--data", ops.a, ops.b, ops.c, "--train", "synthetic-2", "--out-dir",
                               out_dir, "--max-epochs", "400", "--stop-rule", "no-improvement"});
  ASSERT_EQ(eval.wait(scaled(60s)), 0) << eval.stderr_text();
  const std::string out = eval.stdout_text();
  EXPECT_NE(out.find("trained on the data sets of operator 'synthetic-2' only and evaluated on each "
                     "of the 2 other operators"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("SIMULATED operators (their dataset.yaml notes say so): 'synthetic-1', "
                     "'synthetic-2', 'synthetic-3'"),
            std::string::npos)
      << out;
  // The expert is no column: the others are, each on its own 90 classifier samples.
  const auto acc = lines_of(slurp(out_dir + "/one_accuracy.csv"));
  ASSERT_EQ(acc.size(), 11u);
  EXPECT_EQ(acc[0], "progress_bin_lo,progress_bin_hi,synthetic-1,synthetic-3,all");
  const auto confusion = lines_of(slurp(out_dir + "/one_confusion.csv"));
  ASSERT_EQ(confusion.size(), 1u + 3 * 3);
  for (std::size_t op = 0; op < 2; ++op) {
    long sum = 0;
    for (std::size_t g = 0; g < 3; ++g) {
      const auto f = split(confusion[1 + 3 * op + g]);
      ASSERT_EQ(f.size(), 5u);
      EXPECT_EQ(f[0], op == 0 ? "synthetic-1" : "synthetic-3");
      sum += std::stol(f[2]) + std::stol(f[3]) + std::stol(f[4]);
    }
    EXPECT_EQ(sum, 90) << "operator " << op;
  }
  // One training, six networks, each stopped by the no-improvement rule before the cap, at the
  // epoch it reports.
  const auto stops = lines_of(slurp(out_dir + "/one_stop_epochs.csv"));
  ASSERT_EQ(stops.size(), 1u + 6);
  EXPECT_EQ(stops[0], "training,network,epochs,stopped_by,final_mse");
  for (std::size_t i = 1; i < stops.size(); ++i) {
    const auto f = split(stops[i]);
    ASSERT_EQ(f.size(), 5u) << stops[i];
    EXPECT_EQ(f[0], "synthetic-2");
    EXPECT_EQ(f[3], "rule") << stops[i];
    EXPECT_LT(std::stoi(f[2]), 400) << stops[i];
    EXPECT_GT(std::stoi(f[2]), 20) << stops[i];  // the rule needs 20 epochs without improvement
  }

  Process unknown("teleop-eval", {"--data", ops.a, ops.b, "--train", "dave", "--out-dir",
                                  temp_path("one_unknown")});
  EXPECT_EQ(unknown.wait(scaled(30s)), 2);
  EXPECT_NE(unknown.stderr_text().find("--train 'dave': no data set of that operator (operators: "
                                       "'synthetic-1', 'synthetic-2')"),
            std::string::npos)
      << unknown.stderr_text();
  Process alone("teleop-eval", {"--data", ops.a, "--train", "synthetic-1", "--out-dir",
                                temp_path("one_alone")});
  EXPECT_EQ(alone.wait(scaled(30s)), 2);
  EXPECT_NE(alone.stderr_text().find("at least one other operator is needed"), std::string::npos)
      << alone.stderr_text();
}

TEST(TeleopEval, MlpStopShowsTheLossHistoryAndWhereEachRuleStopped) {
  const std::string out_dir = temp_path("mlp_stop");
  Process eval("teleop-eval", {"--mlp-stop", "--max-epochs", "200", "--no-plot", "--out-dir", out_dir});
  ASSERT_EQ(eval.wait(scaled(120s)), 0) << eval.stderr_text();
  EXPECT_NE(eval.stdout_text().find("MSE loss changes are smaller"), std::string::npos)
      << eval.stdout_text();
  const auto history = lines_of(slurp(out_dir + "/mlp_epoch_mse.csv"));
  ASSERT_EQ(history.size(), 1u + 200);
  const auto stops = lines_of(slurp(out_dir + "/mlp_stop_epochs.csv"));
  ASSERT_EQ(stops.size(), 1u + 2 * 6);
  for (std::size_t n = 0; n < 6; ++n) {
    // The rule 'change' run's history, read back; the other run shares it up to its stop (the
    // same seed, the same steps), so where no-improvement stops can be computed from it here.
    std::vector<double> h;
    for (std::size_t e = 1; e < history.size(); ++e) h.push_back(std::stod(split(history[e])[1 + 2 * n]));
    int run = 0, longest = 0, count = 0, fired = 0;
    double best = h[0];
    for (std::size_t e = 1; e < h.size(); ++e) {
      run = std::abs(h[e] - h[e - 1]) < 1e-6 ? run + 1 : 0;
      longest = std::max(longest, run);
      count = h[e] < best - 1e-6 ? 0 : count + 1;
      best = std::min(best, h[e]);
      if (count >= 20 && fired == 0) fired = static_cast<int>(e) + 1;
    }
    const auto change = split(stops[1 + 2 * n]), none = split(stops[2 + 2 * n]);
    ASSERT_EQ(change.size(), 5u);
    ASSERT_EQ(none.size(), 5u);
    EXPECT_EQ(change[1] + "," + change[2] + "," + change[3], "change,200,cap") << stops[1 + 2 * n];
    EXPECT_LT(longest, 20) << change[0] << ": 20 still epochs in a row, yet the rule did not fire";
    ASSERT_GT(fired, 0) << none[0] << ": no-improvement never fired in 200 epochs";
    EXPECT_EQ(none[1] + "," + none[2] + "," + none[3], "no-improvement," + std::to_string(fired) + ",rule")
        << stops[2 + 2 * n];
  }
}

TEST(TeleopEval, LeaveOneOperatorOutNeedsTwoOperators) {
  const std::string a = simulated("only", 1, "18.3", "10.5");
  Process eval("teleop-eval", {"--data", a, "--out-dir", temp_path("e")});
  EXPECT_EQ(eval.wait(scaled(30s)), 2);
  EXPECT_NE(eval.stderr_text().find("needs data sets of at least 2 operators, got 1 "
                                    "('synthetic-1')"),
            std::string::npos)
      << eval.stderr_text();
}

TEST(TeleopTrainAndEval, BadDataSetsAreRefusedWithExitCode2NamingTheFile) {
  const ThreeOperators ops;
  const std::string level =
      damaged(ops.a, "bad_level", "labels.csv", "progress,1,0.2,", "progress,1,0.3,");
  Process train("teleop-train", {"--data", ops.b, level, "--out-dir", temp_path("m")});
  EXPECT_EQ(train.wait(scaled(30s)), 2);
  EXPECT_NE(train.stderr_text().find(level + "/labels.csv:"), std::string::npos)
      << train.stderr_text();
  EXPECT_NE(train.stderr_text().find("column 'level': got '0.3'"), std::string::npos)
      << train.stderr_text();
  EXPECT_FALSE(std::filesystem::exists(temp_path("m") + "/gesture_manus.model"));

  const std::string collecting =
      damaged(ops.b, "collecting", "dataset.yaml", "status: complete", "status: collecting");
  Process eval("teleop-eval", {"--data", ops.a, collecting, ops.c, "--out-dir", temp_path("e")});
  EXPECT_EQ(eval.wait(scaled(30s)), 2);
  EXPECT_NE(eval.stderr_text().find(collecting + "/dataset.yaml:4: status: got 'collecting'"),
            std::string::npos)
      << eval.stderr_text();

  const std::string glove = damaged(ops.c, "glove", "dataset.yaml", "glove_model: joint_angles20",
                                    "glove_model: cyberglove_raw22");
  Process inspect("teleop-dataset", {"inspect", glove});
  EXPECT_EQ(inspect.wait(scaled(30s)), 2);
  EXPECT_NE(inspect.stderr_text().find(glove + "/dataset.yaml:8: glove_model"), std::string::npos)
      << inspect.stderr_text();

  // The same data set twice: refused by both tools before anything is trained.
  Process twice("teleop-train", {"--data", ops.a, ops.b, ops.a + "/", "--out-dir", temp_path("m3")});
  EXPECT_EQ(twice.wait(scaled(30s)), 2);
  EXPECT_NE(twice.stderr_text().find(ops.a + "/: the same data set as " + ops.a + ", given twice"),
            std::string::npos)
      << twice.stderr_text();
  EXPECT_FALSE(std::filesystem::exists(temp_path("m3") + "/gesture_manus.model"));
  Process eval_twice("teleop-eval", {"--data", ops.a, ops.b, ops.b, "--out-dir", temp_path("e3")});
  EXPECT_EQ(eval_twice.wait(scaled(30s)), 2);
  EXPECT_NE(eval_twice.stderr_text().find(ops.b + ": the same data set as " + ops.b),
            std::string::npos)
      << eval_twice.stderr_text();

  Process none("teleop-train", {"--data", temp_path("absent"), "--out-dir", temp_path("m2")});
  EXPECT_EQ(none.wait(scaled(30s)), 2);
  EXPECT_NE(none.stderr_text().find(temp_path("absent") + "/dataset.yaml: missing"),
            std::string::npos)
      << none.stderr_text();
}

}  // namespace
}  // namespace teleop::testing
