// deploy/demo.sh --xr: the whole pipeline from the emulated headset (headless Chromium with
// Meta's WebXR emulation runtime, npm iwer, as an emulated Quest 3), played by
// tests/xr/xr_page_driver.py from the demo's scenario, tests/xr/demo_scenario.json.
//
// The scenario's hands are posed here by forward kinematics (posed_hand.hpp, as
// xr_browser_test.cpp poses its own): the first test checks that the shipped file is exactly
// what posed_hand gives (TELEOP_WRITE_DEMO_SCENARIO=FILE writes it), so the demo plays poses
// of known angles, not numbers of unknown origin. The second runs the demo in that mode and
// reads its summary and report: the SAH hand driven from the headset's VIRTUAL CyberGlove and
// the arm from its wrist, with the operator's latency. Without Chromium, its driver,
// python3-selenium or tests/xr's npm packages the demo says what is missing and the test is
// SKIPPED (reported as not run, never passed).

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>

#include <Eigen/Geometry>

#include "posed_hand.hpp"
#include "support/process.hpp"

namespace teleop::testing {
namespace {

using namespace std::chrono_literals;
using xr::GloveAngles;
using xr::Handedness;

/// A precision pinch: the index curled, the thumb's four angles found (a grid search) to put
/// its tip nearest the index tip (the search of xr_browser_test.cpp).
GloveAngles precision_pinch() {
  GloveAngles a = xr::test::open_hand();
  a[5] = 0.7;
  a[6] = 0.8;
  a[7] = 0.35;
  GloveAngles best = a;
  double best_d = std::numeric_limits<double>::infinity();
  for (double cmc_abd = 0.0; cmc_abd <= 1.2; cmc_abd += 0.05) {
    for (double cmc_flex = -0.6; cmc_flex <= 1.0; cmc_flex += 0.05) {
      for (double mcp = 0.0; mcp <= 0.9; mcp += 0.1) {
        for (double ip = 0.0; ip <= 0.9; ip += 0.1) {
          GloveAngles t = a;
          t[0] = cmc_abd, t[1] = cmc_flex, t[2] = mcp, t[3] = ip;
          const double d = xr::pinch_distance_m(xr::test::posed_hand(t, Handedness::kRight));
          if (d < best_d) best_d = d, best = t;
        }
      }
    }
  }
  return best;
}

/// A hand's 25 joint positions in its own space as iwer takes them: a right hand's mirrored
/// across x (iwer mirrors a right hand's offset matrices back, xr_browser_test.cpp's hand_json).
nlohmann::json joints(const GloveAngles& angles, Handedness side) {
  const double sx = side == Handedness::kRight ? -1.0 : 1.0;
  nlohmann::json out = nlohmann::json::array();
  for (const xr::JointPose& j : xr::test::posed_hand(angles, side).joints) {
    out.push_back({sx * j.position.x(), j.position.y(), j.position.z()});
  }
  return out;
}

/// The demo's scenario: the hands (joint positions by pose), then the steps, each a hand pose
/// at a place (x, y, z in local-floor, m; orientation the identity), a share of the run's
/// frames, and the state teleop-xr must reach before the next step.
nlohmann::json demo_scenario() {
  const GloveAngles pinch = precision_pinch();
  nlohmann::json hands{{"right_open", joints(xr::test::open_hand(), Handedness::kRight)},
                       {"right_power", joints(xr::test::power_grasp(), Handedness::kRight)},
                       {"right_pinch", joints(pinch, Handedness::kRight)},
                       {"left_open", joints(xr::test::open_hand(), Handedness::kLeft)},
                       {"left_pinch", joints(pinch, Handedness::kLeft)}};
  const nlohmann::json left_at = {-0.20, 1.10, -0.35};
  const std::vector<nlohmann::json> path{{0.15, 1.10, -0.35}, {0.15, 1.15, -0.40},
                                         {0.20, 1.20, -0.45}, {0.25, 1.25, -0.50}};
  nlohmann::json steps = nlohmann::json::array();
  const auto step = [&](const std::string& name, const std::string& right, const nlohmann::json& at,
                        const std::string& left, double share, nlohmann::json until) {
    steps.push_back({{"name", name},
                     {"right", {{"pose", right}, {"position", at}}},
                     {"left", {{"pose", left}, {"position", left_at}}},
                     {"share", share},
                     {"until", until}});
  };
  const nlohmann::json none = nlohmann::json::object();
  step("open hand", "right_open", path[0], "left_open", 2, none);
  step("dead-man: the left hand pinches", "right_open", path[0], "left_pinch", 1, {{"deadman", true}});
  for (std::size_t k = 1; k < path.size(); ++k) {
    step("wrist path " + std::to_string(k), "right_open", path[k], "left_pinch", 1.5, none);
  }
  step("power grasp", "right_power", path.back(), "left_pinch", 2.5, none);
  step("precision pinch", "right_pinch", path.back(), "left_pinch", 1.5, none);
  step("dead-man released", "right_open", path.back(), "left_open", 1, {{"deadman", false}});
  return {{"about", "deploy/demo.sh --xr: the emulated headset's scenario, posed by "
                    "tests/unit/xr/posed_hand.hpp (tests/xr/demo_xr_test.cpp writes and checks it)"},
          {"hands", hands},
          {"steps", steps}};
}

/// a and b equal, numbers within 1e-12 (the file holds them in %.17g).
void expect_same(const nlohmann::json& a, const nlohmann::json& b, const std::string& at) {
  if (a.is_number() && b.is_number()) {
    EXPECT_NEAR(a.get<double>(), b.get<double>(), 1e-12) << at;
    return;
  }
  ASSERT_EQ(a.type(), b.type()) << at;
  if (a.is_array()) {
    ASSERT_EQ(a.size(), b.size()) << at;
    for (std::size_t i = 0; i < a.size(); ++i) expect_same(a[i], b[i], at + "[" + std::to_string(i) + "]");
  } else if (a.is_object()) {
    ASSERT_EQ(a.size(), b.size()) << at;
    for (const auto& [k, v] : a.items()) {
      ASSERT_TRUE(b.contains(k)) << at << "." << k;
      expect_same(v, b[k], at + "." + k);
    }
  } else {
    EXPECT_EQ(a, b) << at;
  }
}

TEST(DemoXr, TheShippedScenarioIsWhatPosedHandGives) {
  const nlohmann::json built = demo_scenario();
  if (const char* out = std::getenv("TELEOP_WRITE_DEMO_SCENARIO")) {
    std::ofstream(out) << built.dump(1) << "\n";
    GTEST_SKIP() << "wrote " << out;
  }
  std::ifstream in(source_dir() + "/tests/xr/demo_scenario.json");
  ASSERT_TRUE(in) << "no tests/xr/demo_scenario.json";
  const nlohmann::json shipped = nlohmann::json::parse(in);
  expect_same(built, shipped, "demo_scenario.json");
  // The left hand's pinch closes the dead-man (15 mm), its open hand does not.
  EXPECT_LT(xr::pinch_distance_m(xr::test::posed_hand(precision_pinch(), Handedness::kLeft)), 0.015);
  EXPECT_GT(xr::pinch_distance_m(xr::test::posed_hand(xr::test::open_hand(), Handedness::kLeft)), 0.015);
}

TEST(DemoXr, TheDemoRunsThePipelineFromTheEmulatedHeadset) {
  TestDomain domain;
  const std::string report = temp_path("report.json");
  Process demo(source_dir() + "/deploy/demo.sh",
               {"--no-setup", "--no-build", "--build-dir", std::string(TELEOP_BIN_DIR) + "/..",
                "--xr", "--duration", "4", "--domain", domain.str(), "--report", report});
  const auto code = demo.wait(200s);
  ASSERT_TRUE(code.has_value()) << "the demo did not finish";
  const std::string out = demo.stdout_text(), err = demo.stderr_text();
  // The demo names what the emulated headset lacks (Chromium, its driver, Selenium, iwer).
  if (*code == 1 && err.find("demo: FAILED: --xr needs headless Chromium") != std::string::npos) {
    GTEST_SKIP() << err;
  }
  ASSERT_EQ(*code, 0) << out << err;
  EXPECT_NE(out.find("headset: EMULATED Quest 3"), std::string::npos) << out;
  EXPECT_NE(out.find("demo: OK"), std::string::npos) << out;
  std::ifstream in(report);
  ASSERT_TRUE(in) << "no report at " << report;
  const nlohmann::json r = nlohmann::json::parse(in);
  for (const auto& t : r["topics"]) {
    EXPECT_GT(t["samples"].get<std::uint64_t>(), 20u) << t["topic"];
    if (t["topic"] == "teleop/hand/state") {
      EXPECT_GT(t["status"].value("OK", 0u), 20u) << t["status"];
      EXPECT_GT(t["latency_ms"]["count"].get<std::size_t>(), 20u) << t;
    }
    if (t["topic"] == "teleop/arm/state") {
      // The arm followed the wrist while the left hand's pinch held the dead-man.
      EXPECT_GT(t["status"].value("TRACKING", 0u), 10u) << t["status"];
    }
  }
  // The SAH hand closed for the power grasp: a commanded joint's range in the monitor's trace
  // (trace.csv beside the report: t_s, then commanded_0..12) is well beyond the open hand's.
  std::istringstream trace(slurp(std::filesystem::path(report).parent_path().string() + "/trace.csv"));
  std::string line;
  std::getline(trace, line);
  ASSERT_EQ(line.rfind("t_s,commanded_0,", 0), 0u) << line;
  std::vector<double> lo(13, 1e9), hi(13, -1e9);
  while (std::getline(trace, line)) {
    std::istringstream f(line);
    std::string v;
    std::getline(f, v, ',');
    for (std::size_t j = 0; j < 13 && std::getline(f, v, ','); ++j) {
      if (v.empty()) continue;
      lo[j] = std::min(lo[j], std::stod(v));
      hi[j] = std::max(hi[j], std::stod(v));
    }
  }
  double moved = 0.0;
  for (std::size_t j = 0; j < 13; ++j) moved = std::max(moved, hi[j] - lo[j]);
  EXPECT_GT(moved, 0.3) << "rad: the SAH hand's commands did not close for the power grasp";
}

}  // namespace
}  // namespace teleop::testing
