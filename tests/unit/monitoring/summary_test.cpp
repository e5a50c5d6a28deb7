// teleop-monitor's summary from a report that the statistics classes made.
#include <gtest/gtest.h>

#include <cstdio>
#include <optional>
#include <string>

#include "teleop/monitoring/stats.hpp"
#include "teleop/monitoring/summary.hpp"

namespace teleop::monitoring {
namespace {

constexpr std::int64_t kNow = 1'700'000'000'000'000'000;

Header header(const std::string& source, std::uint64_t seq, std::int64_t stamp, std::int64_t origin) {
  Header h;
  h.source(source);
  h.seq(seq);
  h.stamp_ns(stamp);
  h.origin_stamp_ns(origin);
  return h;
}

/// A report as MonitorComponent::run() makes it: glove and hand state topics, 4 ms from
/// each frame to the glove stamp, 20 ms from each frame to the hand state's receipt.
nlohmann::json report(bool headset) {
  TopicStats glove("teleop/glove"), wrist("teleop/wrist"), state("teleop/hand/state");
  HeadsetLatency h;
  for (std::uint64_t i = 0; i < 10; ++i) {
    const std::int64_t frame = kNow + static_cast<std::int64_t>(i) * 11'000'000;
    const Header g = header("xr@a", i, frame + 4'000'000, frame);
    glove.record(g, std::nullopt, frame + 5'000'000);
    h.on_glove(g);
    const Header w = header(headset ? "xr@a" : "tracker@a", i, frame + 4'000'000, frame);
    wrist.record(w, std::nullopt, frame + 5'000'000);
    h.on_wrist(w);
    state.record(header("hand@a", i, frame + 19'000'000, frame), i + 1, frame + 20'000'000);
  }
  nlohmann::json j;
  j["domain"] = 3;
  j["duration_s"] = 2.0;
  j["qos"] = "built-in default.xml";
  j["secured"] = false;
  j["security"] = "none";
  j["topics"] = {glove.report(2.0), wrist.report(2.0), state.report(2.0)};
  j["latency_estimate"] = "fixed-bin histogram";
  j["arm"] = ArmTrackingStats().report();
  j["recognition"] = RecognitionStats().report();
  if (!h.report().is_null()) j["headset"] = h.report();
  return j;
}

std::string line_with(const std::string& text, const std::string& what) {
  const auto at = text.find(what);
  if (at == std::string::npos) return "";
  const auto start = text.rfind('\n', at) + 1;
  return text.substr(start, text.find('\n', at) - start);
}

TEST(Summary, PrintsTheHeadsetsFrameToGloveAndFrameToHandStateLatency) {
  const std::string s = summary_text(report(true));
  const std::string line = line_with(s, "latency from the headset's XR frames");
  ASSERT_FALSE(line.empty()) << s;
  EXPECT_NE(line.find("(xr@a, docs/xr.md)"), std::string::npos) << line;
  // 4 ms and 20 ms within the histogram's 1 %: printed with 3 decimals.
  double glove_p50 = 0, glove_p99 = 0, state_p50 = 0, state_p99 = 0;
  ASSERT_EQ(std::sscanf(line.substr(line.find("-> teleop/glove stamp")).c_str(),
                        "-> teleop/glove stamp p50 %lf / p99 %lf ms (n=10); -> teleop/hand/state "
                        "received p50 %lf / p99 %lf ms (n=10)",
                        &glove_p50, &glove_p99, &state_p50, &state_p99),
            4)
      << line;
  EXPECT_NEAR(glove_p50, 4.0, 0.04);
  EXPECT_NEAR(glove_p99, 4.0, 0.04);
  EXPECT_NEAR(state_p50, 20.0, 0.2);
  EXPECT_NEAR(state_p99, 20.0, 0.2);
}

TEST(Summary, SaysNothingOfAHeadsetWhenTheGloveIsAnother) {
  const std::string s = summary_text(report(false));
  EXPECT_EQ(s.find("headset"), std::string::npos) << s;
  // The topic table as before: the state's latency, none for the operator's topics.
  EXPECT_NE(line_with(s, "teleop/hand/state").find("(n=10)"), std::string::npos) << s;
  EXPECT_NE(line_with(s, "teleop/glove ").rfind("   -"), std::string::npos) << s;
}

TEST(Summary, FindsTheTopicWithoutFlow) {
  nlohmann::json r = report(false);
  EXPECT_EQ(topic_without_flow(r), std::nullopt);
  TopicStats arm("teleop/arm/state");
  Header h;
  h.source("arm@a");
  arm.record(h, 0, kNow);  // a state, but no applied command: no latency
  r["topics"].push_back(arm.report(1.0));
  EXPECT_EQ(topic_without_flow(r), "teleop/arm/state");
}

TEST(Summary, ListsEachServersCommandSources) {
  CommandSourceStats hand;
  hand.on_state("mapper@a", 2);
  hand.on_state("mapper@a", 2);
  nlohmann::json r;
  r["command_sources"] = {{"hand server", hand.report()}, {"arm server", CommandSourceStats().report()}};
  EXPECT_EQ(command_sources_text(r),
            "arm server command source: none applied; 0 changes; other command writers: none\n"
            "hand server command source: mapper@a (2 states); 0 changes; other command writers: "
            "1 seen and ignored\n");
  EXPECT_EQ(command_sources_text(nlohmann::json::object()), "");
}

}  // namespace
}  // namespace teleop::monitoring
