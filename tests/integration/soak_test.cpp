// deploy/soak.sh, as a user runs it (without the build step, which the test build has done):
// one minute at 100 Hz passes, and its control-path line gives the components' own counts,
// which agree with what the monitor saw; a bad option is refused before anything starts. Its
// verdict (deploy/soak_verdict.py) on a run's logs: a loss within the bound docs/bench.md
// states passes and says so, one beyond it fails naming the hop and the count.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>

#include "support/process.hpp"

namespace teleop::testing {
namespace {

using namespace std::chrono_literals;

std::vector<std::string> soak_args(std::vector<std::string> extra) {
  std::vector<std::string> args{"--no-build", "--build-dir", std::string(TELEOP_BIN_DIR) + "/.."};
  args.insert(args.end(), extra.begin(), extra.end());
  return args;
}

TEST(Soak, OneMinuteAt100HzPassesAndItsControlPathAgreesWithTheMonitor) {
  const std::string out = temp_path("soak");
  Process soak(source_dir() + "/deploy/soak.sh",
               soak_args({"--minutes", "1", "--rate", "100", "--out", out}));
  const auto code = soak.wait(150s);
  ASSERT_TRUE(code.has_value()) << "the soak did not finish";
  const std::string text = soak.stdout_text();
  ASSERT_EQ(*code, 0) << text << soak.stderr_text();
  EXPECT_NE(text.find("soak: PASS"), std::string::npos) << text;

  const std::regex line(
      R"(control path: glove published (\d+), mapper took (\d+) \((\d+) rejected\), hand server )"
      R"(took (\d+) \((\d+) sent to the hand\), the hand applied (\d+); tracker published (\d+), )"
      R"(mapper mapped (\d+), arm server received (\d+))");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(text, m, line)) << text;
  const auto n = [&](int i) { return std::stoull(m[i].str()); };
  // A minute at 100 Hz (the operator runs until stopped, after the minute's report).
  EXPECT_GE(n(1), 5000u);
  EXPECT_GE(n(7), 5000u);
  EXPECT_GT(n(6), n(5) * 9 / 10); // the simulated hand applied them (less those in flight)
  // Each hop lost no more than the bound the verdict names (docs/bench.md), and the counts
  // add up: what the hop's receiver took and what it lost is what its sender gave it.
  const std::regex lost_line(
      R"(control path lost: glove -> mapper (\d+), mapper -> hand server (\d+), tracker -> mapper )"
      R"((\d+), mapper -> arm server (\d+); bound a hop on the normal scheduler: [0-9.]+ % of what )"
      R"(its source published \(glove -> mapper (\d+), mapper -> hand server (\d+), tracker -> )"
      R"(mapper (\d+), mapper -> arm server (\d+);)");
  std::smatch l;
  ASSERT_TRUE(std::regex_search(text, l, lost_line)) << text;
  const auto k = [&](int i) { return std::stoull(l[i].str()); };
  for (int hop = 1; hop <= 4; ++hop) EXPECT_LE(k(hop), k(hop + 4)) << "hop " << hop << ": " << text;
  EXPECT_EQ(n(2) + k(1), n(1));          // the mapper took the glove's samples, less the lost
  EXPECT_EQ(n(4) + k(2), n(2) - n(3));   // the hand server every command, less the lost
  EXPECT_EQ(n(8) + k(3), n(7));
  EXPECT_EQ(n(9) + k(4), n(8));
  // The monitor's whole-run report, an independent count: what it received and what it
  // found missing add up to what the glove and tracker said they published.
  std::ifstream in(out + "/report.json");
  ASSERT_TRUE(in) << "no report in " << out;
  const auto r = nlohmann::json::parse(in);
  for (const auto& t : r["topics"]) {
    const auto topic = t["topic"].get<std::string>();
    if (topic != "teleop/glove" && topic != "teleop/wrist") continue;
    const auto seen = t["samples"].get<std::uint64_t>() + t["lost"].get<std::uint64_t>();
    EXPECT_EQ(seen, topic == "teleop/glove" ? n(1) : n(7)) << topic;
  }
}

TEST(Soak, RefusesABadRealTimePriorityBeforeStartingAnything) {
  for (const char* bad : {"0", "100", "fast", "-3"}) {
    Process soak(source_dir() + "/deploy/soak.sh", soak_args({"--rt-priority", bad}));
    const auto code = soak.wait(10s);
    ASSERT_TRUE(code.has_value()) << bad;
    EXPECT_EQ(*code, 2) << bad << ": " << soak.stderr_text();
    EXPECT_NE(soak.stderr_text().find(std::string("--rt-priority '") + bad + "'"), std::string::npos)
        << soak.stderr_text();
    EXPECT_EQ(soak.stdout_text().find("soak: 1 min"), std::string::npos) << soak.stdout_text();
  }
}

/// A finished run's folder as the verdict reads it: one minute's monitor report, the RSS
/// table, and the components' exit lines with these counts (the formats the components log).
std::string run_folder(const std::string& name, std::uint64_t glove, std::uint64_t mapped_glove,
                       std::uint64_t sent, std::uint64_t tracker, std::uint64_t mapped_wrist,
                       std::uint64_t received) {
  const std::string out = temp_path(name);
  std::filesystem::create_directories(out);
  nlohmann::json minute;
  for (const char* t : {"teleop/glove", "teleop/wrist", "teleop/hand/command",
                        "teleop/arm/command", "teleop/hand/state", "teleop/arm/state"}) {
    minute["topics"].push_back({{"topic", t}, {"samples", 1000}, {"lost", 0}});
  }
  std::ofstream(out + "/minutes.jsonl") << minute.dump() << "\n";
  std::ofstream(out + "/rss.tsv") << "minute\tmapper\n1\t20000\n";
  const auto log = [&](const char* file, const std::string& line) {
    std::ofstream(out + "/" + file + ".log") << "[x] info: " << line << "\n";
  };
  log("glove", "published " + std::to_string(glove) + " samples (0 ticks overran)");
  log("tracker", "published " + std::to_string(tracker) + " samples; refused 0");
  log("mapper", "mapped " + std::to_string(mapped_glove) + " glove samples (0 in pose mode) and " +
                    std::to_string(mapped_wrist) + " wrist samples; rejected 0 glove and 0 wrist");
  log("hand-server", "sent " + std::to_string(sent) +
                         " commands (0 rejected, 0 saturated, 0 speed-limited, 0 dropped by the "
                         "rate limit of 1000 Hz, 0 pending at exit, 0 held back while bus-off, 0 "
                         "held back while the hand was at fault, 0 held back for another host, 0 "
                         "held back before the hand was ready, 0 held back before the hand "
                         "reported its joints)");
  log("hand-sim", "applied " + std::to_string(sent) + " commands");
  log("arm-server", "received " + std::to_string(received) + " commands (0 refused)");
  return out;
}

struct Verdict {
  int code;
  std::string text;
};
Verdict verdict_of(const std::string& out, const std::string& scheduler) {
  Process v("/usr/bin/python3", {source_dir() + "/deploy/soak_verdict.py", out, "1", scheduler});
  const auto code = v.wait(30s);
  return {code.value_or(-1), v.stdout_text() + v.stderr_text()};
}

TEST(SoakVerdict, ALossWithinTheStatedBoundPassesAndSaysSo) {
  // 60 000 a minute (1 kHz); the normal scheduler's bound is 0.1 %: 60 a hop.
  const Verdict v = verdict_of(run_folder("within", 60000, 59981, 59981, 60000, 59984, 59984), "normal");
  EXPECT_EQ(v.code, 0) << v.text;
  EXPECT_NE(v.text.find("control path: lost 19 on glove -> mapper, 16 on tracker -> mapper, "
                        "within the bound for the normal scheduler"),
            std::string::npos)
      << v.text;
  EXPECT_NE(v.text.find("soak: PASS"), std::string::npos) << v.text;
}

TEST(SoakVerdict, ALossBeyondTheStatedBoundFailsNamingTheHopAndTheCount) {
  // 200 lost between the mapper and the hand server: beyond 60 on the normal scheduler.
  const Verdict v = verdict_of(run_folder("beyond", 60000, 60000, 59800, 60000, 60000, 60000), "normal");
  EXPECT_EQ(v.code, 1) << v.text;
  EXPECT_NE(v.text.find("soak: FAIL: control path mapper -> hand server: 200 samples lost, "
                        "beyond the bound of 60"),
            std::string::npos)
      << v.text;
  // Under SCHED_FIFO the bound is tighter: 45 lost between the glove and the mapper.
  const Verdict rt = verdict_of(run_folder("beyond-rt", 60000, 59955, 59955, 60000, 60000, 60000), "rt");
  EXPECT_EQ(rt.code, 1) << rt.text;
  EXPECT_NE(rt.text.find("control path glove -> mapper: 45 samples lost, beyond the bound of 30"),
            std::string::npos)
      << rt.text;
}

}  // namespace
}  // namespace teleop::testing
