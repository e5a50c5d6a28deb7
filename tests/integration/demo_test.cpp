// deploy/demo.sh, as a user runs it (without the install and build steps, which the test
// build has done): exits 0, prints the summary, and writes a report in which every topic
// flowed and both robot states carry operator-to-robot latency; with paper 2's gesture
// mapping on the ADAPT hand too.

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "support/process.hpp"

namespace teleop::testing {
namespace {

using namespace std::chrono_literals;

TEST(Demo, RunsThePipelineAndReportsEveryTopicWithLatency) {
  TestDomain domain;
  const std::string report = temp_path("report.json");
  Process demo(source_dir() + "/deploy/demo.sh",
               {"--no-setup", "--no-build", "--build-dir", std::string(TELEOP_BIN_DIR) + "/..",
                "--duration", "6", "--domain", domain.str(), "--report", report});
  const auto code = demo.wait(60s);
  ASSERT_TRUE(code.has_value()) << "the demo did not finish";
  ASSERT_EQ(*code, 0) << demo.stdout_text() << demo.stderr_text();
  const std::string out = demo.stdout_text();
  EXPECT_NE(out.find("teleop-dds summary"), std::string::npos) << out;
  EXPECT_NE(out.find("demo: OK"), std::string::npos) << out;

  std::ifstream in(report);
  ASSERT_TRUE(in) << "no report at " << report;
  const nlohmann::json r = nlohmann::json::parse(in);
  ASSERT_EQ(r["topics"].size(), 6u);
  for (const auto& t : r["topics"]) {
    // 600 published; discovery of a new participant can take a few seconds on a loaded
    // machine (start-up time is a benchmark figure), so only a share must have flowed.
    EXPECT_GT(t["samples"].get<std::uint64_t>(), 100u) << t["topic"];
  }
  for (const auto& t : r["topics"]) {
    const std::string name = t["topic"];
    if (name == "teleop/hand/state" || name == "teleop/arm/state") {
      EXPECT_GT(t["latency_ms"]["count"].get<std::size_t>(), 100u) << name;
      EXPECT_GT(t["latency_ms"]["p50"].get<double>(), 0.0) << name;
    }
  }
  // The arm's tracking error and its limit and singularity events are in the summary.
  EXPECT_NE(out.find("arm tracking error"), std::string::npos) << out;
  EXPECT_NE(out.find("arm events:"), std::string::npos) << out;
  const auto& arm = r["arm"];
  EXPECT_GT(arm["tracking_error_mm"]["count"].get<std::size_t>(), 100u);
  EXPECT_LT(arm["tracking_error_mm"]["p99"].get<double>(), 20.0);  // the synthetic wrist is reachable
  EXPECT_EQ(arm["events"]["refused_commands"].get<std::uint64_t>(), 0u);
}

TEST(Demo, RunsPaperTwosGestureMappingAndShowsTheGestureShares) {
  TestDomain domain;
  const std::string report = temp_path("report.json");
  Process demo(
      source_dir() + "/deploy/demo.sh",
      {"--no-setup", "--no-build", "--build-dir", std::string(TELEOP_BIN_DIR) + "/..", "--duration",
       "6", "--domain", domain.str(), "--report", report, "--mapping", "gesture"});
  const auto code = demo.wait(60s);
  ASSERT_TRUE(code.has_value()) << "the demo did not finish";
  ASSERT_EQ(*code, 0) << demo.stdout_text() << demo.stderr_text();
  const std::string out = demo.stdout_text();
  EXPECT_NE(out.find("hand commands by mode: gesture 100.0 %"), std::string::npos) << out;
  EXPECT_NE(out.find("gestures recognised: power"), std::string::npos) << out;
  EXPECT_NE(out.find("demo: OK"), std::string::npos) << out;
  std::ifstream in(report);
  ASSERT_TRUE(in) << "no report at " << report;
  const nlohmann::json r = nlohmann::json::parse(in);
  const auto& modes = r["recognition"]["modes"];
  ASSERT_TRUE(modes.contains("gesture")) << modes;
  EXPECT_GT(modes["gesture"].get<std::uint64_t>(), 100u);
  // The mapping implies the ADAPT hand: the server and the SIMULATED hand run its profile,
  // so the 12-motor commands are applied (hand states carry the operator's latency), none is
  // refused, and the states are OK.
  EXPECT_NE(out.find("hand: 'adapt' (id 2: 12 joints in motor units"), std::string::npos) << out;
  EXPECT_NE(out.find("(0 rejected,"), std::string::npos) << out;
  EXPECT_EQ(out.find("HAND PROFILE MISMATCH"), std::string::npos) << out;
  for (const auto& t : r["topics"]) {
    if (t["topic"] == "teleop/hand/state") {
      EXPECT_GT(t["latency_ms"]["count"].get<std::size_t>(), 100u) << t;
      ASSERT_TRUE(t.contains("status")) << t;
      EXPECT_GT(t["status"].value("OK", 0u), 100u) << t["status"];
    }
  }
  ASSERT_TRUE(r["recognition"].contains("progress")) << r["recognition"];
  EXPECT_GT(r["recognition"]["progress"]["max"].get<double>(), 0.5);
  EXPECT_NE(out.find("gesture progress p (hand commands): mean"), std::string::npos) << out;
}

TEST(Demo, RefusesAnUnknownOption) {
  Process demo(source_dir() + "/deploy/demo.sh", {"--no-setup", "--frobnicate"});
  EXPECT_EQ(demo.wait(10s), 2);
  EXPECT_NE(demo.stderr_text().find("unknown option '--frobnicate'"), std::string::npos);
}

}  // namespace
}  // namespace teleop::testing
