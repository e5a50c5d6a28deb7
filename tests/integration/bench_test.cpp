// deploy/bench.sh --quick and its analysis (tests/bench/bench_report.py), so that the tool
// does not rot: it runs through, the floor beside the raw Fast DDS pair (best-effort and
// reliable), both hands' pipelines (SAH and ADAPT) and the training from labelled data sets
// have their figures, and results.json is one well-formed object per figure with its
// baseline. No timing is asserted here: the figures are the benchmark's to report.

#include <gtest/gtest.h>

#include <cstdlib>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

#include "support/process.hpp"
#include "support/sanitizers.hpp"

namespace teleop::testing {
namespace {

using namespace std::chrono_literals;

std::string read_all(const std::string& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(Bench, QuickRunWritesOneObjectPerFigureWithItsBaseline) {
#if defined(TELEOP_TEST_UNDER_ASAN)
  // The benchmarks under AddressSanitizer measure the sanitizer (a quick run took 249 s of
  // its 300 s limit there, against about a minute in the normal build, which runs it).
  GTEST_SKIP() << "benchmark figures under AddressSanitizer mean nothing; the normal build runs it";
#endif
  const std::string out = temp_path("bench");
  // The loaded variant's busy loops at SCHED_IDLE: this test checks the report's flow, and the
  // tests beside it must keep their cores (a CI run at -j4 lost two beside loops at nice 0),
  // as must the sanitizer build deploy/test.sh runs at idle priority beside the tests.
  ::setenv("TELEOP_BENCH_HOG_NICE", "idle", 1);
  // At nice 10: its training and kernels keep a core busy for tens of seconds, and the tests
  // beside it (a real-time data collection, say) must keep theirs.
  Process bench("/usr/bin/nice",
                {"-n", "10", source_dir() + "/deploy/bench.sh",
                 "--quick", "--no-setup", "--no-build", "--build-dir",
                 std::string(TELEOP_BIN_DIR) + "/..", "--rates", "100", "--transports", "udp",
                 "--no-security", "--out", out});
  const auto code = bench.wait(300s);
  ASSERT_TRUE(code.has_value()) << "the bench did not finish";
  ASSERT_EQ(*code, 0) << bench.stdout_text() << bench.stderr_text();
  const std::string table = bench.stdout_text();
  for (const char* section : {"FLOOR", "RAW PAIR", "PIPELINE SAH UDP 100 Hz", "PIPELINE ADAPT UDP 100 Hz", "DELAY LINE",
                              "START-UP", "TRAINING", "CAMERA TRACKER", "KERNELS"}) {
    EXPECT_NE(table.find(section), std::string::npos) << section << " missing from:\n" << table;
  }
  EXPECT_EQ(read_all(out + "/table.txt"), table.substr(table.find("machine:")));

  const nlohmann::json r = nlohmann::json::parse(read_all(out + "/results.json"));
  ASSERT_TRUE(r.is_array());
  std::set<std::string> names, groups;
  for (const auto& f : r) {
    ASSERT_TRUE(f.is_object()) << f;
    for (const char* key : {"name", "value", "unit", "baseline", "ratio"}) {
      ASSERT_TRUE(f.contains(key)) << key << " missing in " << f;
    }
    ASSERT_TRUE(f["name"].is_string()) << f;
    ASSERT_TRUE(f["unit"].is_string()) << f;
    for (const char* key : {"value", "baseline", "ratio"}) {
      EXPECT_TRUE(f[key].is_number() || f[key].is_null()) << key << " in " << f;
    }
    if (f["value"].is_number() && f["baseline"].is_number() && f["baseline"].get<double>() != 0) {
      EXPECT_NEAR(f["ratio"].get<double>(),
                  f["value"].get<double>() / f["baseline"].get<double>(), 1e-9) << f;
    }
    EXPECT_TRUE(names.insert(f["name"].get<std::string>()).second) << "twice: " << f["name"];
    const std::string name = f["name"];
    groups.insert(name.substr(0, name.find('/')));
  }
  // The real-time variant runs where SCHED_FIFO is permitted (root in CI), and says when not.
  const bool fifo = std::system("chrt -f 1 true >/dev/null 2>&1") == 0;
  std::set<std::string> expected{"floor", "rawpair", "pipeline", "goal", "delay", "startup",
                                 "training", "kernel", "loaded", "camera"};
  if (fifo) {
    expected.insert({"rt", "loaded-rt"});
  } else {
    EXPECT_NE(bench.stderr_text().find("SCHED_FIFO is not permitted here"), std::string::npos)
        << bench.stderr_text();
  }
  EXPECT_EQ(groups, expected);
  if (fifo) {
    for (const char* name :
         {"rt/pipeline/sah/udp/100Hz/hand/operator -> hand state received (end to end)/p99",
          "loaded-rt/pipeline/sah/udp/100Hz/arm/operator -> arm state received (end to end)/p99"}) {
      const auto it = std::find_if(r.begin(), r.end(), [&](const auto& f) { return f["name"] == name; });
      ASSERT_NE(it, r.end()) << name;
      EXPECT_TRUE((*it)["value"].is_number()) << *it;
      EXPECT_TRUE((*it)["baseline"].is_number()) << *it;
    }
    EXPECT_NE(table.find("every component SCHED_FIFO 20, end to end"), std::string::npos) << table;
    // The components really ran under it: the bench's own record of each command.
    EXPECT_NE(read_all(out + "/rt-pipeline/commands.txt").find("hand-server: chrt -f 20 "),
              std::string::npos);
  }
  // Flow, not timing: the end-to-end stages of both hands, their goals, the floor, the delay
  // line, the start-up and the training from data sets have figures and baselines.
  for (const char* name : {"pipeline/sah/udp/100Hz/hand/operator -> hand state received (end to end)/p50",
                           "pipeline/sah/udp/100Hz/arm/operator -> arm state received (end to end)/p50",
                           "pipeline/adapt/udp/100Hz/hand/operator -> hand state received (end to end)/p50",
                           "pipeline/adapt/udp/100Hz/hand/operator -> hand server (2 hops)/p50",
                           "goal/sah/udp/100Hz/component_overhead_p50",
                           "goal/adapt/udp/100Hz/component_overhead_p50",
                           "startup/sah/tuned_announcements/first_hand_state",
                           "camera/error_mm/p99", "camera/cost_ms/p99",
                           "startup/adapt/tuned_announcements/first_hand_state",
                           "training/1op/gesture_model", "training/1op/direct_model",
                           "training/3op/gesture_model",
                           "floor/udp/100Hz/one_hop/p50", "delay/1000ms/error/mean",
                           "rawpair/best_effort/udp/100Hz/one_hop/p50",
                           "rawpair/reliable/udp/100Hz/one_hop/p50",
                           "floor/udp/100Hz/one_hop_vs_rawpair_best_effort/p50",
                           "goal/floor/udp/100Hz/one_hop_vs_rawpair_p50",
                           "loaded/delay/1000ms/error/mean",
                           "loaded/pipeline/sah/udp/100Hz/hand/operator -> hand state received (end to end)/p99"}) {
    const auto it = std::find_if(r.begin(), r.end(), [&](const auto& f) { return f["name"] == name; });
    ASSERT_NE(it, r.end()) << name;
    EXPECT_TRUE((*it)["value"].is_number()) << *it;
    EXPECT_TRUE((*it)["baseline"].is_number()) << *it;
  }
  // The ADAPT hand's own commands reached its server: none lost, at the rate asked.
  for (const char* name : {"pipeline/adapt/udp/100Hz/lost/hand_server/hand_command",
                           "pipeline/adapt/udp/100Hz/rate/hand_command"}) {
    const auto it = std::find_if(r.begin(), r.end(), [&](const auto& f) { return f["name"] == name; });
    ASSERT_NE(it, r.end()) << name;
    EXPECT_TRUE((*it)["value"].is_number()) << *it;
  }
  EXPECT_NE(table.find("adapt udp 100 Hz: operator -> hand server"), std::string::npos) << table;
  EXPECT_NE(table.find("one hop udp 100 Hz: pipeline hop p50"), std::string::npos) << table;
  EXPECT_NE(table.find("UNDER LOAD ("), std::string::npos) << table;
  EXPECT_NE(table.find("loaded: delay error mean"), std::string::npos) << table;
  EXPECT_TRUE(std::filesystem::exists(out + "/plots/pipeline-sah-udp-100-hand.png"));
  EXPECT_TRUE(std::filesystem::exists(out + "/plots/pipeline-adapt-udp-100-hand.png"));
}

TEST(Bench, ReportNamesTheFileAndLineOfBadInput) {
  const std::string dir = temp_path("run");
  std::filesystem::create_directories(dir + "/floor-udp-100");
  std::ofstream(dir + "/floor-udp-100/latency.csv") << "seq,stamp_ns,recv_ns\n0,10,20\n1,20,x\n";
  Process report("/usr/bin/python3", {source_dir() + "/tests/bench/bench_report.py", dir});
  EXPECT_EQ(report.wait(30s), 1);
  EXPECT_NE(report.stderr_text().find("latency.csv:3: column 'recv_ns': got 'x'"), std::string::npos)
      << report.stderr_text();
  EXPECT_FALSE(std::filesystem::exists(dir + "/results.json"));
}

TEST(Bench, RefusesAnUnknownOption) {
  Process bench(source_dir() + "/deploy/bench.sh", {"--no-setup", "--frobnicate"});
  EXPECT_EQ(bench.wait(10s), 2);
  EXPECT_NE(bench.stderr_text().find("unknown option '--frobnicate'"), std::string::npos);
}

TEST(Bench, RefusesAHandItDoesNotKnow) {
  Process bench(source_dir() + "/deploy/bench.sh", {"--no-setup", "--hands", "sah shadow"});
  EXPECT_EQ(bench.wait(10s), 2);
  EXPECT_NE(bench.stderr_text().find("--hands: 'shadow' is not sah or adapt"), std::string::npos)
      << bench.stderr_text();
}

}  // namespace
}  // namespace teleop::testing
