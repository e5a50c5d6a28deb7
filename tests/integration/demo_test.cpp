// deploy/demo.sh, as a user runs it (without the install and build steps, which the test
// build has done): exits 0, prints the summary, and writes a report in which every topic
// flowed and both robot states carry operator-to-robot latency, and beside it the plots
// (valid PNGs, drawn from the run's own report and trace); with paper 2's gesture mapping on
// the ADAPT hand too.

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "support/process.hpp"

namespace teleop::testing {
namespace {

using namespace std::chrono_literals;

/// A PNG's size from its IHDR chunk, {0, 0} unless the file starts with the PNG signature
/// and an IHDR.
std::pair<std::uint32_t, std::uint32_t> png_size(const std::string& path) {
  const std::string b = slurp(path);
  if (b.size() < 24 || b.compare(0, 8, "\x89PNG\r\n\x1a\n") != 0 || b.compare(12, 4, "IHDR") != 0) {
    return {0, 0};
  }
  const auto be32 = [&](std::size_t i) {
    std::uint32_t v = 0;
    for (std::size_t k = 0; k < 4; ++k) v = v << 8 | static_cast<unsigned char>(b[i + k]);
    return v;
  };
  return {be32(16), be32(20)};
}

/// The demo's plots beside `report`: both PNGs valid, the histogram's data the report's own
/// counts, the traces' data the monitor's trace of this run, the summary naming each PNG.
void expect_plots(const std::string& report, const nlohmann::json& r, const std::string& out,
                  std::size_t joints) {
  const std::string dir = std::filesystem::path(report).parent_path().string();
  for (const char* name : {"latency_histogram.png", "joint_traces.png"}) {
    EXPECT_NE(out.find("plots: " + dir + "/" + name), std::string::npos) << out;
  }
  const auto [hw, hh] = png_size(dir + "/latency_histogram.png");
  EXPECT_EQ(hw, 1000u);
  EXPECT_EQ(hh, 600u);
  const auto [tw, th] = png_size(dir + "/joint_traces.png");
  EXPECT_GE(tw, 640u);
  EXPECT_GE(th, 400u);
  EXPECT_FALSE(std::filesystem::exists(dir + "/joint_traces.png.tmp"));

  // latency_histogram.dat: one row per bin (low, high, then a count per topic that carried
  // latency), the same counts as the report's histograms.
  std::istringstream dat(slurp(dir + "/latency_histogram.dat"));
  std::vector<std::string> topics;
  std::vector<std::vector<std::uint64_t>> rows;
  for (std::string line; std::getline(dat, line);) {
    std::istringstream f(line);
    if (line.rfind("# low_ms high_ms ", 0) == 0) {
      std::string w;
      f >> w >> w >> w;
      while (f >> w) topics.push_back(w);
    } else if (!line.empty() && line[0] != '#') {
      double lo = 0, hi = 0;
      f >> lo >> hi;
      rows.emplace_back();
      for (std::uint64_t c = 0; f >> c;) rows.back().push_back(c);
    }
  }
  ASSERT_FALSE(topics.empty()) << slurp(dir + "/latency_histogram.dat");
  ASSERT_EQ(rows.size(), 30u);
  std::size_t checked = 0;
  for (const auto& t : r["topics"]) {
    const auto& counts = t["latency_histogram"]["counts"];
    ASSERT_EQ(counts.size(), 32u);
    std::uint64_t sum = 0;
    for (const auto& c : counts) sum += c.get<std::uint64_t>();
    EXPECT_EQ(sum, t["latency_ms"]["count"].get<std::uint64_t>()) << t["topic"];
    const auto col = std::find(topics.begin(), topics.end(), t["topic"].get<std::string>());
    if (sum == 0) continue;
    ASSERT_NE(col, topics.end()) << t["topic"];
    const auto k = static_cast<std::size_t>(col - topics.begin());
    for (std::size_t i = 0; i < 30; ++i) {
      ASSERT_EQ(rows[i].size(), topics.size());
      EXPECT_EQ(rows[i][k], counts[i + 1].get<std::uint64_t>()) << t["topic"] << " bin " << i;
    }
    ++checked;
  }
  EXPECT_GE(checked, 4u) << "commands and states carry latency";

  // trace.csv: the monitor's, with the hand's joints commanded and measured, 20 rows a second.
  std::istringstream trace(slurp(dir + "/trace.csv"));
  std::string header;
  std::getline(trace, header);
  EXPECT_EQ(header.rfind("t_s,commanded_0,", 0), 0u) << header;
  EXPECT_NE(header.find(",measured_" + std::to_string(joints - 1) + ",arm_target_x"),
            std::string::npos)
      << header;
  std::size_t n = 0;
  for (std::string line; std::getline(trace, line); ++n) {
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), 2 * joints + 6) << line;
  }
  EXPECT_GT(n, 40u) << "6 s at 20 rows a second, less start-up";
  EXPECT_NE(out.find(std::to_string(n) + " rows of trace.csv"), std::string::npos)
      << "the title the plot was drawn with";
}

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
  expect_plots(report, r, out, 13);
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
  expect_plots(report, r, out, 12);
}

TEST(Demo, SaysThePlotsWereSkippedWithoutGnuplot) {
  // The plotter as the demo runs it, with no gnuplot on the PATH: a line saying why, exit 0.
  Process plots("/usr/bin/env",
                {"PATH=/nonexistent", "/usr/bin/python3", source_dir() + "/deploy/demo_plots.py",
                 temp_path("report.json"), temp_path("trace.csv"), temp_path("")});
  EXPECT_EQ(plots.wait(20s), 0) << plots.stderr_text();
  EXPECT_NE(plots.stdout_text().find("plots: skipped: gnuplot is missing (Debian gnuplot-nox"),
            std::string::npos)
      << plots.stdout_text();
  EXPECT_FALSE(std::filesystem::exists(temp_path("latency_histogram.png")));
}

TEST(Demo, RefusesAnUnknownOption) {
  Process demo(source_dir() + "/deploy/demo.sh", {"--no-setup", "--frobnicate"});
  EXPECT_EQ(demo.wait(10s), 2);
  EXPECT_NE(demo.stderr_text().find("unknown option '--frobnicate'"), std::string::npos);
}

/// The demo with `args`, refused: exit 2 within 10 s (a run takes its --duration and more),
/// its first stderr line holding each of `expected`, and nothing made in its build folder.
void expect_refused(const std::vector<std::string>& args, const std::vector<std::string>& expected) {
  const std::string build = temp_path("refused-build");
  std::vector<std::string> all{"--no-setup", "--no-build", "--build-dir", build};
  all.insert(all.end(), args.begin(), args.end());
  Process demo(source_dir() + "/deploy/demo.sh", all);
  std::string what;
  for (const auto& a : args) what += a + " ";
  EXPECT_EQ(demo.wait(10s), 2) << what << "\n" << demo.stderr_text();
  const std::vector<std::string> lines = lines_of(demo.stderr_text());
  ASSERT_FALSE(lines.empty()) << what;
  for (const auto& e : expected) EXPECT_NE(lines.front().find(e), std::string::npos) << what << "\n" << lines.front();
  EXPECT_FALSE(std::filesystem::exists(build)) << what << ": something was made before the refusal";
}

TEST(Demo, RefusesBadValuesAtOnceNamingTheOptionAndWhatItTakes) {
  // --duration 0 waited 32 s and then failed.
  expect_refused({"--duration", "0"}, {"--duration '0': expected seconds in (0, 3600]"});
  expect_refused({"--duration", "-1"}, {"--duration '-1'"});
  expect_refused({"--duration", "ten"}, {"--duration 'ten'"});
  expect_refused({"--duration", "1e3"}, {"--duration '1e3'"});
  expect_refused({"--duration", "4000"}, {"--duration '4000'"});
  expect_refused({"--domain", "3", "--duration"}, {"option --duration needs a value"});
  expect_refused({"--mapping"}, {"option --mapping needs a value"});
  expect_refused({"--domain", "300"}, {"--domain '300': expected an integer in [0, 232]"});
  expect_refused({"--domain", "two"}, {"--domain 'two'"});
  expect_refused({"--mapping", "gestures"}, {"--mapping 'gestures': expected joint, fuzzy, hybrid"});
  expect_refused({"--arm", "ur5"}, {"--arm 'ur5': expected fr3 or tx90"});
  expect_refused({"--hand", "leap"}, {"--hand 'leap': expected sah, adapt or a hand profile file"});
  expect_refused({"--http", "80a"}, {"--http '80a': expected a TCP port"});
  expect_refused({"--qos", "/nonexistent/qos.xml"}, {"--qos '/nonexistent/qos.xml': no such file"});
  expect_refused({"--frobnicate"}, {"unknown option '--frobnicate'"});
}

TEST(Demo, RefusesAMappingAndAHandOrAGloveThatDoNotFitBeforeAnythingStarts) {
  // Paper 1's default mapping on paper 2's hand: every command was refused by the hand server,
  // and the demo ended with "monitor exited with code 3".
  expect_refused({"--arm", "tx90", "--hand", "adapt"},
                 {"--mapping hybrid and --hand adapt do not fit", "13 values in rad",
                  "hand 'adapt' takes 12 in motor units", "pass --hand sah"});
  expect_refused({"--mapping", "gesture", "--hand", "sah"},
                 {"--mapping gesture and --hand sah do not fit", "hand 'sah' takes 13 in rad",
                  "pass --hand adapt"});
  expect_refused({"--mapping", "direct", "--hand", source_dir() + "/config/hands/leap.yaml"},
                 {"--mapping direct and --hand", "hand 'leap' takes 16 in rad"});
  expect_refused({"--glove-args", "--operator gesture"},
                 {"the gesture operator (--operator gesture), 20 joint angles do not fit --mapping hybrid",
                  "pass --mapping gesture or direct"});
  expect_refused({"--mapping", "gesture", "--glove-args", "--device /dev/ttyUSB0"},
                 {"a CyberGlove (--device), raw counts do not fit --mapping gesture"});
}

/// A UDP port on loopback that was free a moment ago (bound, then released).
int free_udp_port() {
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t n = sizeof a;
  if (fd < 0 || ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 ||
      ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &n) != 0) {
    ADD_FAILURE() << "no UDP port";
  }
  ::close(fd);
  return ntohs(a.sin_port);
}

TEST(Demo, WhenTheMapperRefusesTheGlovesSamplesTheHeadlineNamesTheMapperAndItsReason) {
  // Glove datagrams of 20 joint angles (the documented sender's model 1) into paper 1's
  // default hybrid mapping, which takes a raw CyberGlove: the mapper refuses every sample, no
  // hand command flows, and the monitor exits 3. The headline (the first and the last line)
  // names the mapper and its reason, as its log gives it, not the monitor.
  TestDomain domain;
  const int port = free_udp_port();
  Process sender("/usr/bin/python3", {source_dir() + "/docs/examples/glove_udp_sender.py", "--port",
                                      std::to_string(port), "--seconds", "120"});
  Process demo(source_dir() + "/deploy/demo.sh",
               {"--no-setup", "--no-build", "--build-dir", std::string(TELEOP_BIN_DIR) + "/..",
                "--duration", "3", "--domain", domain.str(), "--glove-args",
                "--port " + std::to_string(port)});
  const auto code = demo.wait(60s);
  sender.stop(5s);
  ASSERT_TRUE(code.has_value()) << "the demo did not finish";
  EXPECT_EQ(*code, 1) << demo.stdout_text() << demo.stderr_text();
  const std::vector<std::string> lines = lines_of(demo.stderr_text());
  ASSERT_FALSE(lines.empty());
  for (const std::string& line : {lines.front(), lines.back()}) {
    EXPECT_EQ(line.rfind("demo: FAILED: mapper: ", 0), 0u) << demo.stderr_text();
    EXPECT_NE(line.find("not a raw CyberGlove (20 values)"), std::string::npos) << line;
    EXPECT_NE(line.find("nothing with latency on teleop/hand/command"), std::string::npos) << line;
  }
  EXPECT_NE(lines.front().find("mapped 0 glove"), std::string::npos) << lines.front();
}

TEST(Demo, AComponentThatDiesMidRunIsNamedWithHowItEnded) {
  // The mapper killed while the operator runs: the demo fails at once (not after --duration),
  // its first and last lines naming the mapper and the signal.
  TestDomain domain;
  Process demo(source_dir() + "/deploy/demo.sh",
               {"--no-setup", "--no-build", "--build-dir", std::string(TELEOP_BIN_DIR) + "/..",
                "--duration", "60", "--domain", domain.str()});
  // The mapper of this demo (its domain is the test's own), once it maps.
  std::string pid;
  ASSERT_TRUE(eventually(
      [&] {
        if (demo.stdout_text().find("logs in ") == std::string::npos) return false;
        Process pgrep("/usr/bin/pgrep", {"-f", "teleop-mapper --domain " + domain.str() + " "});
        if (pgrep.wait(5s) != 0) return false;
        pid = lines_of(pgrep.stdout_text()).front();
        return true;
      },
      20s))
      << demo.stdout_text() << demo.stderr_text();
  Process kill("/bin/kill", {"-KILL", pid});
  ASSERT_EQ(kill.wait(5s), 0);
  const auto code = demo.wait(30s);
  ASSERT_TRUE(code.has_value()) << "the demo did not stop at once";
  EXPECT_EQ(*code, 1);
  // The demo's own lines (bash adds one of its own for a job killed by a signal).
  std::vector<std::string> lines;
  for (const std::string& l : lines_of(demo.stderr_text())) {
    if (l.rfind("demo: ", 0) == 0) lines.push_back(l);
  }
  ASSERT_FALSE(lines.empty()) << demo.stderr_text();
  EXPECT_EQ(lines.front().rfind("demo: FAILED: mapper: killed by signal 9 (SIGKILL)", 0), 0u) << demo.stderr_text();
  EXPECT_EQ(lines.back().rfind("demo: FAILED: mapper: killed by signal 9 (SIGKILL)", 0), 0u) << demo.stderr_text();
}

}  // namespace
}  // namespace teleop::testing
