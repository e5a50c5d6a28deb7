// teleop::webview's pure pieces: the arm model's JSON for the page (every DH value and the
// flange, for both conventions), the latency histograms' edges, and the status timeline
// (segments, gaps, the window, and its bound however long and however fast it flaps).

#include "teleop/webview/live.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <string>

#include "teleop/config/arm_config.hpp"
#include "teleop/core/error.hpp"
#include "teleop/kinematics/models.hpp"

namespace teleop::webview {
namespace {

constexpr std::int64_t kS = 1'000'000'000;

void expect_model(const kinematics::ArmModel& m, const std::string& source) {
  const auto j = nlohmann::json::parse(arm_model_json(m, source));
  EXPECT_EQ(j["name"], m.name);
  EXPECT_EQ(j["source"], source);
  EXPECT_EQ(j["convention"],
            m.convention == kinematics::DhConvention::kModified ? "modified" : "standard");
  ASSERT_EQ(j["dof"].get<int>(), m.dof());
  ASSERT_EQ(j["joints"].size(), m.joints.size());
  for (std::size_t i = 0; i < m.joints.size(); ++i) {
    const auto& ji = j["joints"][i];
    EXPECT_EQ(ji["a_m"].get<double>(), m.joints[i].a) << i;
    EXPECT_EQ(ji["alpha_rad"].get<double>(), m.joints[i].alpha) << i;
    EXPECT_EQ(ji["d_m"].get<double>(), m.joints[i].d) << i;
    EXPECT_EQ(ji["theta_offset_rad"].get<double>(), m.joints[i].theta_offset) << i;
    EXPECT_EQ(ji["q_min_rad"].get<double>(), m.limits[i].q_min) << i;
    EXPECT_EQ(ji["q_max_rad"].get<double>(), m.limits[i].q_max) << i;
  }
  ASSERT_EQ(j["flange"].size(), 16u);
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) {
      EXPECT_EQ(j["flange"][static_cast<std::size_t>(4 * r + c)].get<double>(),
                m.flange.matrix()(r, c));
    }
  }
}

TEST(ArmModelJson, CarriesEveryValueOfBothShippedArms) {
  expect_model(kinematics::franka_fr3(), "built-in fr3");
  expect_model(kinematics::staubli_tx90(), "built-in tx90");
  // The shipped files too, as the arm server loads them, and a flange with a rotation.
  const auto tx90 = config::load_arm_server_config(TELEOP_SOURCE_DIR "/config/arm/tx90.yaml");
  expect_model(tx90.arm, "config/arm/tx90.yaml");
  kinematics::ArmModel turned = kinematics::franka_fr3();
  turned.flange.rotate(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()));
  expect_model(turned, "turned");
}

TEST(ArmModelJson, RefusesAModelOfNoOrTooManyJoints) {
  kinematics::ArmModel empty;
  EXPECT_THROW(arm_model_json(empty, "x"), Error);
  kinematics::ArmModel many = kinematics::franka_fr3();
  many.joints.resize(17);
  many.limits.resize(17);
  EXPECT_THROW(arm_model_json(many, "x"), Error);
}

TEST(LatencyBins, AreFiveADecadeFromTenMicrosecondsToTenSeconds) {
  const auto& e = latency_bin_edges_ms();
  ASSERT_EQ(e.size(), 31u);
  EXPECT_DOUBLE_EQ(e.front(), 0.01);
  EXPECT_NEAR(e.back(), 10000.0, 1e-9);
  EXPECT_NEAR(e[5], 0.1, 1e-15);
  for (std::size_t i = 1; i < e.size(); ++i)
    EXPECT_NEAR(e[i] / e[i - 1], std::pow(10.0, 0.2), 1e-12);
}

TEST(StatusTimeline, JoinsStatesOfOneStatusAndEndsAStatusWhereTheNextBegins) {
  StatusTimeline t(60.0);
  for (int i = 0; i <= 100; ++i) t.add("OK", 100 * kS + i * kS / 100);  // 1 s of OK at 100 Hz
  for (int i = 1; i <= 50; ++i) t.add("STALE_COMMAND", 101 * kS + i * kS / 100);
  const auto s = t.segments(102 * kS);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].status, "OK");
  EXPECT_EQ(s[0].from_ns, 100 * kS);
  EXPECT_EQ(s[0].to_ns, 101 * kS + kS / 100);  // until the first STALE_COMMAND
  EXPECT_EQ(s[1].status, "STALE_COMMAND");
  EXPECT_EQ(s[1].to_ns, 101 * kS + kS / 2);
  const auto j = nlohmann::json::parse(t.json(102 * kS));
  ASSERT_EQ(j.size(), 2u);
  EXPECT_NEAR(j[0]["from_s"].get<double>(), -2.0, 1e-9);
  EXPECT_NEAR(j[1]["to_s"].get<double>(), -0.5, 1e-9);
  EXPECT_EQ(j[1]["status"], "STALE_COMMAND");
}

TEST(StatusTimeline, ShowsASilenceAsAGapAndIgnoresStatesOutOfOrder) {
  StatusTimeline t(60.0, 240, 1.0);
  t.add("OK", 10 * kS);
  t.add("OK", 11 * kS);
  t.add("OK", 15 * kS);  // 4 s without a state: a new segment, the gap stays
  t.add("OK", 12 * kS);  // older than the latest: ignored
  const auto s = t.segments(16 * kS);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].to_ns, 11 * kS);
  EXPECT_EQ(s[1].from_ns, 15 * kS);
  EXPECT_EQ(s[1].to_ns, 15 * kS);
}

TEST(StatusTimeline, KeepsOnlyTheWindowAndClipsItsStart) {
  StatusTimeline t(10.0);
  t.add("NO_COMMAND", 0);
  t.add("OK", 5 * kS);
  for (int i = 11; i <= 60; ++i) t.add("OK", i * kS / 2);  // 5.5 s .. 30 s, every 0.5 s
  EXPECT_EQ(t.size(), 1u);  // NO_COMMAND ended 25 s before the latest state: dropped
  const auto j = nlohmann::json::parse(t.json(30 * kS));
  ASSERT_EQ(j.size(), 1u);
  EXPECT_DOUBLE_EQ(j[0]["from_s"].get<double>(), -10.0);  // clipped to the window
  EXPECT_DOUBLE_EQ(j[0]["to_s"].get<double>(), 0.0);
  // Long after the last state, nothing reaches into the window.
  EXPECT_TRUE(t.segments(100 * kS).empty());
}

TEST(StatusTimeline, StaysBoundedHoweverFastTheStatusFlaps) {
  StatusTimeline t(60.0, 240);
  for (int i = 0; i < 100000; ++i) t.add(i % 2 ? "OK" : "STALE_COMMAND", i * kS / 1000);
  EXPECT_EQ(t.size(), 240u);
  const auto s = t.segments(100 * kS);
  ASSERT_EQ(s.size(), 240u);
  EXPECT_EQ(s.back().from_ns, 99999 * kS / 1000);  // the latest changes are the ones kept
  EXPECT_LT(t.json(100 * kS).size(), 240u * 80);
}

TEST(StatusTimeline, RefusesAWindowOrBoundThatMeansNothing) {
  EXPECT_THROW(StatusTimeline(0.0), Error);
  EXPECT_THROW(StatusTimeline(10.0, 0), Error);
  EXPECT_THROW(StatusTimeline(10.0, 10, 0.0), Error);
}

}  // namespace
}  // namespace teleop::webview
