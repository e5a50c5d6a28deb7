// teleop::monitoring's statistics on known sequences (docs/webview.md, "The monitor's report").
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "teleop/monitoring/stats.hpp"

namespace teleop::monitoring {
namespace {

constexpr std::int64_t kNow = 1'700'000'000'000'000'000;  // some CLOCK_REALTIME, ns

Header header(const std::string& source, std::uint64_t seq, std::int64_t origin_ns = 0) {
  Header h;
  h.source(source);
  h.seq(seq);
  h.stamp_ns(origin_ns);
  h.origin_stamp_ns(origin_ns);
  return h;
}

nlohmann::json feed(const std::vector<std::uint64_t>& seqs, const std::string& source = "glove@a") {
  TopicStats t("teleop/glove");
  for (const auto s : seqs) t.record(header(source, s), std::nullopt, kNow);
  return t.report(1.0);
}

TEST(TopicStats, CountsEveryNumberAGapSkips) {
  const auto r = feed({0, 1, 2, 5, 6, 10});
  EXPECT_EQ(r["samples"], 6u);
  EXPECT_EQ(r["lost"], 5u);  // 3, 4 and 7, 8, 9
  EXPECT_EQ(r["out_of_order"], 0u);
  EXPECT_EQ(r["publishers"], 1u);
}

TEST(TopicStats, CountsDuplicatesAsOutOfOrderNeverAsLost) {
  const auto r = feed({0, 1, 2, 2, 2, 3});
  EXPECT_EQ(r["lost"], 0u);
  EXPECT_EQ(r["out_of_order"], 2u);
}

TEST(TopicStats, KeepsALateSampleCountedAsLostWhenItsGapWasSeen) {
  // 2 before 1: the gap at 2 counts 1 lost; 1 arriving late is out of order, not un-lost.
  const auto r = feed({0, 2, 1, 3});
  EXPECT_EQ(r["lost"], 1u);
  EXPECT_EQ(r["out_of_order"], 1u);
}

TEST(TopicStats, CountsARestartFromZeroAndTheSeqWrapAsOutOfOrderNotAsAHugeLoss) {
  const auto restart = feed({0, 1, 2, 3, 0, 1, 2});
  EXPECT_EQ(restart["lost"], 0u);
  EXPECT_EQ(restart["out_of_order"], 3u);
  constexpr std::uint64_t kMax = std::numeric_limits<std::uint64_t>::max();
  const auto wrap = feed({kMax - 2, kMax - 1, kMax, 0, 1});
  EXPECT_EQ(wrap["lost"], 0u);
  EXPECT_EQ(wrap["out_of_order"], 2u);
}

TEST(TopicStats, TracksEachPublishersSeqApart) {
  TopicStats t("teleop/glove");
  for (std::uint64_t s = 0; s < 5; ++s) {
    t.record(header("glove@a", s), std::nullopt, kNow);
    t.record(header("glove@b", 100 + s), std::nullopt, kNow);
  }
  const auto r = t.report(2.0);
  EXPECT_EQ(r["samples"], 10u);
  EXPECT_EQ(r["lost"], 0u);
  EXPECT_EQ(r["publishers"], 2u);
  EXPECT_DOUBLE_EQ(r["rate_hz"].get<double>(), 5.0);
}

TEST(TopicStats, GivesThePercentilesOfAKnownSetWithinOnePercent) {
  TopicStats t("teleop/hand/command");
  // Latencies 1, 2, .. 100 ms, in a shuffled order.
  for (int i = 0; i < 100; ++i) {
    const int ms = 1 + (i * 37) % 100;
    t.record(header("mapper@a", static_cast<std::uint64_t>(i), kNow - ms * 1'000'000LL),
             std::nullopt, kNow);
  }
  const auto l = t.report(1.0)["latency_ms"];
  EXPECT_EQ(l["count"], 100u);
  EXPECT_DOUBLE_EQ(l["min"].get<double>(), 1.0);  // exact
  EXPECT_DOUBLE_EQ(l["max"].get<double>(), 100.0);
  EXPECT_NEAR(l["mean"].get<double>(), 50.5, 1e-9);
  EXPECT_NEAR(l["p50"].get<double>(), 50.0, 0.5);  // nearest rank: the 50th of 100
  EXPECT_NEAR(l["p99"].get<double>(), 99.0, 0.99);
  const auto live = t.live();
  EXPECT_NEAR(live["latency_p50_ms"].get<double>(), 50.0, 0.5);
  std::uint64_t binned = 0;
  const auto report = t.report(1.0);
  for (const auto& c : report["latency_histogram"]["counts"]) binned += c.get<std::uint64_t>();
  EXPECT_EQ(binned, 100u);
}

TEST(TopicStats, CountsAStateTopicsLatencyOncePerAppliedCommand) {
  TopicStats t("teleop/hand/state");
  const std::int64_t origin = kNow - 3'000'000;
  for (std::uint64_t s = 0; s < 4; ++s) t.record(header("hand@a", s, origin), 7, kNow + 1'000'000 * s);
  t.record(header("hand@a", 4, origin + 1), 8, kNow);
  t.record(header("hand@a", 5, 0), 0, kNow);  // nothing applied yet: no latency
  const auto l = t.report(1.0)["latency_ms"];
  EXPECT_EQ(l["count"], 2u);
  EXPECT_NEAR(l["max"].get<double>(), 3.0, 1e-9);  // the first state of command 7
}

TEST(TopicStats, StartsAnIntervalAfterEachTake) {
  TopicStats t("teleop/glove");
  t.record(header("g", 0), std::nullopt, kNow);
  t.record(header("g", 3), std::nullopt, kNow);
  const auto first = t.take_interval(1.0);
  EXPECT_EQ(first["samples"], 2u);
  EXPECT_EQ(first["lost"], 2u);
  t.record(header("g", 4), std::nullopt, kNow);
  const auto second = t.take_interval(0.5);
  EXPECT_EQ(second["samples"], 1u);
  EXPECT_EQ(second["lost"], 0u);
  EXPECT_DOUBLE_EQ(second["rate_hz"].get<double>(), 2.0);
  EXPECT_EQ(t.report(1.0)["samples"], 3u);  // the whole run keeps counting
}

TEST(ConfusionMatrix, CountsByIdAndRefusesNoneInside) {
  evaluation::BasicConfusionMatrix<0, 9> c;
  EXPECT_TRUE(c.contains(0));
  EXPECT_TRUE(c.contains(9));
  EXPECT_FALSE(c.contains(-1));
  EXPECT_FALSE(c.contains(10));
  c.add(3, 3);
  c.add(3, 3);
  c.add(0, 5);
  EXPECT_EQ(c.at(3, 3), 2u);
  EXPECT_EQ(c.at(0, 5), 1u);
  EXPECT_EQ(c.at(5, 0), 0u);
  EXPECT_EQ(c.at(10, 0), 0u);
  EXPECT_EQ(c.total(), 3u);
  EXPECT_EQ(c.right(), 2u);
  EXPECT_NEAR(c.accuracy_percent(), 200.0 / 3.0, 1e-12);
}

TEST(ConfusionMatrixDeathTest, AbortsNamingAnIdOutsideIt) {
  evaluation::BasicConfusionMatrix<1, 3> c;
  EXPECT_DEATH(c.add(0, 2), "ids 1..3 given truth 0, predicted 2");
}

TEST(RecognitionStats, JoinsPerformedAndRecognisedOnTheGloveStamp) {
  RecognitionStats r;
  r.on_glove(100, 3);
  r.on_glove(200, 0);
  r.on_glove(300, -1);  // a device glove: performs nothing known
  r.on_glove(400, 12);  // not a class
  r.on_command(100, 3, MODE_JOINT, 0.0);
  r.on_command(200, 5, MODE_JOINT, 0.0);
  r.on_command(300, 1, MODE_JOINT, 0.0);
  r.on_command(500, 2, MODE_JOINT, 0.0);  // no glove sample of that stamp
  const auto j = r.report();
  const auto c = r.confusion();
  EXPECT_EQ(c.total(), 2u);
  EXPECT_EQ(c.at(3, 3), 1u);
  EXPECT_EQ(c.at(0, 5), 1u);
  EXPECT_EQ(j["confusion"][3][3], 1u);
  EXPECT_EQ(j["confusion"][0][5], 1u);
  EXPECT_EQ(j["modes"]["joint"], 4u);
  EXPECT_FALSE(j.contains("progress"));
}

TEST(RecognitionStats, DropsWhatFindsNoPartnerWithinTheKeptTime) {
  RecognitionStats r;
  r.on_command(100, 3, MODE_JOINT, 0.0);
  r.compact(1'000, 500);  // 100 < 1000 - 500: dropped
  r.on_glove(100, 3);
  EXPECT_FALSE(r.report().contains("confusion"));
}

TEST(RecognitionStats, AveragesPaperTwosProgressOverGestureCommands) {
  RecognitionStats r;
  for (const double p : {0.2, 1.0, 0.6}) r.on_command(1, 1, MODE_GESTURE, p);
  r.on_command(2, 1, MODE_GESTURE, std::numeric_limits<double>::quiet_NaN());
  r.on_command(3, 0, MODE_JOINT, 0.9);
  const auto p = r.report()["progress"];
  EXPECT_EQ(p["count"], 3u);
  EXPECT_NEAR(p["mean"].get<double>(), 0.6, 1e-12);
  EXPECT_DOUBLE_EQ(p["max"].get<double>(), 1.0);
  EXPECT_NEAR(p["closed_share"].get<double>(), 1.0 / 3.0, 1e-12);
}

Pose pose(double x, double y, double z, double w, double qx, double qy, double qz) {
  Pose p;
  p.position().x(x);
  p.position().y(y);
  p.position().z(z);
  p.orientation().w(w);
  p.orientation().x(qx);
  p.orientation().y(qy);
  p.orientation().z(qz);
  return p;
}

TEST(PoseError, MatchesHandComputedDistancesAndAngles) {
  const Pose origin = pose(0, 0, 0, 1, 0, 0, 0);
  EXPECT_DOUBLE_EQ(position_error(origin, pose(0.003, 0.004, 0, 1, 0, 0, 0)), 0.005);  // 3-4-5
  EXPECT_DOUBLE_EQ(position_error(pose(1, 2, 3, 1, 0, 0, 0), pose(1, 2, 3, 0, 1, 0, 0)), 0.0);
  const double h = std::sqrt(0.5);
  // 90 deg about z: q = (cos 45, 0, 0, sin 45); dot with the identity is cos 45.
  EXPECT_NEAR(orientation_error_rad(origin, pose(0, 0, 0, h, 0, 0, h)), std::numbers::pi / 2, 1e-12);
  // q and -q are one rotation.
  EXPECT_NEAR(orientation_error_rad(origin, pose(0, 0, 0, -h, 0, 0, -h)), std::numbers::pi / 2, 1e-12);
  // 180 deg about x.
  EXPECT_NEAR(orientation_error_rad(origin, pose(0, 0, 0, 0, 1, 0, 0)), std::numbers::pi, 1e-12);
  EXPECT_DOUBLE_EQ(orientation_error_rad(origin, origin), 0.0);
  // 60 deg about y from 30 deg about y: 30 deg apart.
  const double a = std::numbers::pi / 12, b = std::numbers::pi / 6;
  EXPECT_NEAR(orientation_error_rad(pose(0, 0, 0, std::cos(a), 0, std::sin(a), 0),
                                    pose(0, 0, 0, std::cos(b), 0, std::sin(b), 0)),
              std::numbers::pi / 6, 1e-12);
}

ArmState arm_state(const std::string& source, ArmStatus status, double dx_m, std::uint64_t joint_limit) {
  ArmState s;
  s.header().source(source);
  s.status(status);
  s.target(pose(0, 0, 0, 1, 0, 0, 0));
  const double h = std::sqrt(0.5);
  s.ee_pose(pose(dx_m, 0, 0, h, h, 0, 0));  // 90 deg about x
  s.manipulability(0.05 + dx_m);
  s.joint_limit_events(joint_limit);
  return s;
}

TEST(ArmTrackingStats, MeasuresTrackingStatesOnlyAndSumsEachServersLastEvents) {
  ArmTrackingStats t;
  t.on_state(arm_state("arm@a", ARM_TRACKING, 0.005, 1));
  t.on_state(arm_state("arm@a", ARM_TRACKING, 0.002, 2));
  t.on_state(arm_state("arm@a", ARM_HOLDING, 0.5, 3));  // not tracking: no error counted
  t.on_state(arm_state("arm@b", ARM_HOLDING, 0.5, 10));
  const auto r = t.report();
  EXPECT_EQ(r["tracking_error_mm"]["count"], 2u);
  EXPECT_NEAR(r["tracking_error_mm"]["max"].get<double>(), 5.0, 1e-9);
  EXPECT_NEAR(r["tracking_error_deg"]["max"].get<double>(), 90.0, 1e-9);
  EXPECT_NEAR(r["min_manipulability"].get<double>(), 0.052, 1e-12);
  EXPECT_EQ(r["events"]["joint_limit"], 13u);  // arm@a's last (3) + arm@b's (10)
}

TEST(CommandSourceStats, ListsTheSourcesInTheOrderTheyCommanded) {
  CommandSourceStats c;
  c.on_state("", 1);  // nothing applied yet
  c.on_state("mapper@a", 1);
  c.on_state("mapper@a", 2);
  c.on_state("mapper@b", 2);
  c.on_state("mapper@a", 1);
  const auto r = c.report();
  ASSERT_EQ(r["sources"].size(), 3u);
  EXPECT_EQ(r["sources"][0]["source"], "mapper@a");
  EXPECT_EQ(r["sources"][0]["states"], 2u);
  EXPECT_EQ(r["sources"][1]["source"], "mapper@b");
  EXPECT_EQ(r["changes"], 2u);
  EXPECT_EQ(r["max_command_writers"], 2u);
}

TEST(HeadsetLatency, MeasuresFrameToGloveOfAGlovePublisherThatAlsoPublishesTheWrist) {
  HeadsetLatency h;
  for (std::uint64_t i = 0; i < 50; ++i) {
    Header g = header("xr@a", i, kNow);
    g.stamp_ns(kNow + 12'000'000);  // 12 ms after the frame
    h.on_glove(g);
    Header other = header("glove@a", i, kNow);
    other.stamp_ns(kNow + 1'000'000);
    h.on_glove(other);
  }
  EXPECT_FALSE(h.headset());  // no wrist yet: a glove like any other
  EXPECT_TRUE(h.report().is_null());
  h.on_wrist(header("tracker@a", 0, kNow));
  EXPECT_FALSE(h.headset());
  h.on_wrist(header("xr@a", 0, kNow));
  ASSERT_TRUE(h.headset());
  const auto r = h.report();
  EXPECT_EQ(r["source"], "xr@a");
  EXPECT_EQ(r["frame_to_glove_ms"]["count"], 50u);
  EXPECT_NEAR(r["frame_to_glove_ms"]["p50"].get<double>(), 12.0, 0.12);
}

}  // namespace
}  // namespace teleop::monitoring
