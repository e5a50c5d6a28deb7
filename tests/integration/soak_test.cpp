// deploy/soak.sh, as a user runs it (without the build step, which the test build has done):
// one minute at 100 Hz passes, and its control-path line gives the components' own counts,
// which agree with what the monitor saw; a bad option is refused before anything starts.

#include <gtest/gtest.h>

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
  EXPECT_EQ(n(2), n(1));          // the mapper took every glove sample
  EXPECT_EQ(n(4), n(2) - n(3));   // the hand server every command the mapper published
  EXPECT_GT(n(6), n(5) * 9 / 10); // the simulated hand applied them (less those in flight)
  EXPECT_EQ(n(8), n(7));
  EXPECT_EQ(n(9), n(8));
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

}  // namespace
}  // namespace teleop::testing
