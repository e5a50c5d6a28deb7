// deploy/demo.sh on every robot in config/ and every hardware backend that fits it, each
// against its SIMULATED stand-in (docs/hardware.md): the CAN hand (teleop-hand-sim), the
// Dynamixel chain on a pseudo-terminal (teleop-dynamixel-sim), the ros2_control node
// (teleop-ros2-control-sim) for a hand and for an arm, and the arm's simulated joints. One short
// run per combination, paired so that every hand-backend pair and every arm-backend pair runs
// once (7 runs, not the 28 of the whole product); and the combinations that do not fit are
// refused at once, naming what to pass. The hands and arms are read from config/, so a robot
// added there without its combinations here fails the test.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "support/process.hpp"

namespace teleop::testing {
namespace {

using namespace std::chrono_literals;

/// What the demo runs on each hand of config/hands/: the mapping that fits it (none: no
/// mapping of the project makes its joints) and the hand backends that fit it.
struct HandFit {
  std::string hand;     // what --hand is given
  std::string mapping;  // empty: refused whatever the mapping
  std::vector<std::string> backends;
};
const std::map<std::string, HandFit> kHands{
    {"sah.yaml", {"sah", "hybrid", {"can", "ros2_control"}}},
    {"adapt.yaml", {"adapt", "gesture", {"can", "ros2_control"}}},
    {"adapt_dynamixel.yaml", {"config/hands/adapt_dynamixel.yaml", "gesture", {"dynamixel", "ros2_control"}}},
    {"leap.yaml", {"config/hands/leap.yaml", "", {}}},
    {"sah_ros2_control.yaml", {"config/hands/sah_ros2_control.yaml", "hybrid", {"ros2_control"}}},
};
const std::vector<std::string> kArmBackends{"simulated", "ros2_control"};

/// The YAML files of `dir`; with `profiles_only`, those with a top-level `joints:` (a hand
/// profile; config/hands/ also holds waypoint files recorded on a hand).
std::set<std::string> files_in(const std::string& dir, bool profiles_only = false) {
  std::set<std::string> out;
  for (const auto& e : std::filesystem::directory_iterator(source_dir() + "/" + dir)) {
    if (e.path().extension() != ".yaml") continue;
    if (profiles_only) {
      std::ifstream in(e.path());
      std::string line;
      bool profile = false;
      while (!profile && std::getline(in, line)) profile = line.rfind("joints:", 0) == 0;
      if (!profile) continue;
    }
    out.insert(e.path().filename().string());
  }
  return out;
}

std::string hand_arg(const HandFit& h) {
  return h.hand.find('/') == std::string::npos ? h.hand : source_dir() + "/" + h.hand;
}

TEST(DemoBackends, EveryRobotInConfigRunsOnEveryBackendThatFitsIt) {
  // Every hand and arm of config/ is in this test's table.
  std::set<std::string> hands;
  for (const auto& [file, fit] : kHands) hands.insert(file);
  ASSERT_EQ(files_in("config/hands", true), hands) << "a hand profile of config/hands/ without its combinations here";
  const std::set<std::string> arms = files_in("config/arm");
  ASSERT_EQ(arms, (std::set<std::string>{"fr3.yaml", "tx90.yaml"}));

  // The arm-backend pairs, handed out in turn to the hand-backend runs.
  std::vector<std::pair<std::string, std::string>> arm_pairs;
  for (const std::string& backend : kArmBackends) {
    for (const std::string& arm : arms) arm_pairs.emplace_back(arm.substr(0, arm.size() - 5), backend);
  }
  std::set<std::pair<std::string, std::string>> arm_pairs_run;
  std::size_t runs = 0;
  for (const auto& [file, fit] : kHands) {
    for (const std::string& backend : fit.backends) {
      const auto& [arm, arm_backend] = arm_pairs[runs % arm_pairs.size()];
      const std::string what = fit.hand + " on " + backend + ", " + arm + " on " + arm_backend;
      SCOPED_TRACE(what);
      TestDomain domain;
      const std::string report = temp_path("report-" + std::to_string(runs) + ".json");
      Process demo(source_dir() + "/deploy/demo.sh",
                   {"--no-setup", "--no-build", "--build-dir", std::string(TELEOP_BIN_DIR) + "/..",
                    "--duration", "1.5", "--domain", domain.str(), "--report", report, "--mapping",
                    fit.mapping, "--hand", hand_arg(fit), "--hand-hardware", backend, "--arm", arm,
                    "--arm-hardware", arm_backend});
      const auto code = demo.wait(60s);
      ++runs;
      arm_pairs_run.emplace(arm, arm_backend);
      ASSERT_TRUE(code.has_value()) << "the demo did not finish";
      ASSERT_EQ(*code, 0) << demo.stdout_text() << demo.stderr_text();
      const std::string out = demo.stdout_text();
      EXPECT_NE(out.find("demo: OK"), std::string::npos) << out;
      // The stand-in of each backend ran, and the summary says so.
      if (backend == "dynamixel") {
        EXPECT_NE(out.find("hand bus: Dynamixel chain on "), std::string::npos) << out;
        EXPECT_NE(out.find("0 goals and 0 torque enables before the position was read, 0 goals outside the limits"),
                  std::string::npos)
            << out;
      } else if (backend == "ros2_control") {
        EXPECT_NE(out.find("hand bus: ros2_control hand: forward_position controller hand_position_controller"),
                  std::string::npos)
            << out;
      } else {
        EXPECT_NE(out.find("hand bus: simulated CAN over UDP loopback"), std::string::npos) << out;
      }
      if (arm_backend == "ros2_control") {
        EXPECT_NE(out.find("arm hardware: ros2_control arm: forward_position controller"), std::string::npos) << out;
      } else {
        EXPECT_EQ(out.find("arm hardware:"), std::string::npos) << out;
      }
      // The hand applied commands (OK states carrying the operator's latency, which the
      // demo's monitor requires) and the arm tracked the wrist.
      std::ifstream in(report);
      ASSERT_TRUE(in) << "no report at " << report;
      const nlohmann::json r = nlohmann::json::parse(in);
      for (const auto& t : r["topics"]) {
        if (t["topic"] == "teleop/hand/state") {
          EXPECT_GT(t["status"].value("OK", 0u), 10u) << t["status"];
          EXPECT_GT(t["latency_ms"]["count"].get<std::size_t>(), 10u) << t;
        }
        if (t["topic"] == "teleop/arm/state") {
          EXPECT_GT(t["status"].value("TRACKING", 0u), 10u) << t["status"];
        }
      }
    }
  }
  EXPECT_EQ(runs, 7u);
  EXPECT_EQ(arm_pairs_run.size(), arm_pairs.size()) << "an arm on a backend that no run took";
}

/// The demo with `args` refused at once (exit 2), its one line holding `expected`.
void expect_refused(const std::vector<std::string>& args, const std::string& expected) {
  std::vector<std::string> all{"--no-setup", "--no-build", "--build-dir", temp_path("refused-build")};
  all.insert(all.end(), args.begin(), args.end());
  Process demo(source_dir() + "/deploy/demo.sh", all);
  EXPECT_EQ(demo.wait(10s), 2) << demo.stderr_text();
  EXPECT_NE(demo.stderr_text().find(expected), std::string::npos) << demo.stderr_text();
}

TEST(DemoBackends, ABackendThatDoesNotFitTheHandIsRefusedNamingWhatToPass) {
  for (const auto& [file, fit] : kHands) {
    for (const std::string backend : {"can", "dynamixel", "ros2_control"}) {
      const bool fits = std::find(fit.backends.begin(), fit.backends.end(), backend) != fit.backends.end();
      if (fits || fit.mapping.empty()) continue;
      SCOPED_TRACE(fit.hand + " on " + backend);
      expect_refused({"--mapping", fit.mapping, "--hand", hand_arg(fit), "--hand-hardware", backend},
                     "--hand-hardware " + backend + " and hand '");
    }
  }
  // No mapping makes the LEAP Hand's 16 joints, on any backend.
  for (const std::string mapping : {"hybrid", "gesture"}) {
    expect_refused({"--mapping", mapping, "--hand", source_dir() + "/config/hands/leap.yaml"},
                   "hand 'leap' takes 16 in rad");
  }
  // Paper 1 on a Dynamixel hand: none in config/hands/ takes the SAH's joints.
  expect_refused({"--hand-hardware", "dynamixel", "--mapping", "hybrid"},
                 "no Dynamixel hand in config/hands/ takes paper 1's 13 SAH joints");
  expect_refused({"--hand-hardware", "ethercat"}, "--hand-hardware 'ethercat': expected can, dynamixel or ros2_control");
  expect_refused({"--arm-hardware", "urscript"}, "--arm-hardware 'urscript': expected simulated or ros2_control");
  expect_refused({"--hand-device", "/tmp/leap-tty"}, "it needs --hand-hardware dynamixel");
  expect_refused({"--hand-hardware", "dynamixel", "--hand-device", "/dev/null"}, "--hand-device '/dev/null' exists");
  expect_refused({"--hand-hardware", "dynamixel", "--hand-device", "/nonexistent/link"},
                 "--hand-device '/nonexistent/link': no folder /nonexistent");
}

TEST(DemoBackends, DynamixelAloneRunsPaper2OnTheSimulatedServoHandOnALinkGiven) {
  // deploy/demo.sh --hand-hardware dynamixel --hand-device LINK: the ADAPT-style servo hand and
  // paper 2's gesture mapping, the SIMULATED chain served on LINK.
  TestDomain domain;
  const std::string link = temp_path("dxl-link");
  Process demo(source_dir() + "/deploy/demo.sh",
               {"--no-setup", "--no-build", "--build-dir", std::string(TELEOP_BIN_DIR) + "/..",
                "--duration", "1.5", "--domain", domain.str(), "--hand-hardware", "dynamixel",
                "--hand-device", link});
  const auto code = demo.wait(60s);
  ASSERT_TRUE(code.has_value()) << "the demo did not finish";
  ASSERT_EQ(*code, 0) << demo.stdout_text() << demo.stderr_text();
  const std::string out = demo.stdout_text();
  EXPECT_NE(out.find("mapping gesture, hand " + source_dir() + "/config/hands/adapt_dynamixel.yaml"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("hand bus: Dynamixel chain on " + link + " at 3000000 baud, 12 XL330-M288 servos"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("0 servos with torque on at exit"), std::string::npos) << out;
  EXPECT_NE(out.find("demo: OK"), std::string::npos) << out;
}

}  // namespace
}  // namespace teleop::testing
