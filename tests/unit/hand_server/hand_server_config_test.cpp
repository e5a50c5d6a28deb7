// teleop::hand::load_hand_server_config, the hand server's config file: the shipped file loads,
// the rad keys override an SAH profile's limits and safe pose and are refused for a hand in
// motor units, every refusal names file and key; and CommandSeqGaps, the count of commands lost
// between the ones received.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "teleop/core/error.hpp"
#include "teleop/hand/hand_server_config.hpp"

namespace teleop::hand {
namespace {

std::string file_with(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

/// The error's text for a file of `text`, or "" when it loads.
std::string refusal(const std::string& text, const HandProfile& profile = sah_profile()) {
  try {
    (void)load_hand_server_config(file_with("hand_server.yaml", text), profile);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(HandServerConfig, TheShippedFileAndNoFileGiveTheDefaults) {
  const HandServerConfig none = load_hand_server_config("", adapt_profile());
  EXPECT_EQ(none.controller.profile.name, "adapt");
  EXPECT_EQ(none.controller.command_timeout_ms, 200.0);
  const HandServerConfig shipped = load_hand_server_config(
      std::string(TELEOP_SOURCE_DIR) + "/config/components/hand_server.yaml", sah_profile());
  EXPECT_EQ(shipped.controller.command_timeout_ms, 200.0);
  EXPECT_EQ(shipped.controller.safe_pose_after_ms, 1000.0);
  EXPECT_EQ(shipped.can_hand.bus_off_recovery, BusOffRecovery::kAuto);
  // The safe pose goes out with the heartbeat.
  EXPECT_EQ(shipped.controller.safe_pose_resend_ms, shipped.can_hand.heartbeat_period_ms);
}

TEST(HandServerConfig, TheRadKeysOverrideAnSahsLimitsAndSafePose) {
  const std::string lo = "[0, -0.2, 0, 0, -0.2, 0, 0, -0.2, 0, 0, -0.2, 0, 0]";
  const std::string hi = "[1, 0.2, 1, 1, 0.2, 1, 1, 0.2, 1, 1, 0.2, 1, 1]";
  const HandServerConfig c = load_hand_server_config(
      file_with("rad.yaml", "y_min_rad: " + lo + "\ny_max_rad: " + hi +
                                "\nsafe_pose_rad: [0.5, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]\n"
                                "safe_pose_speed_rad_s: 0.2\nbus_off_recovery: manual\n"),
      sah_profile());
  EXPECT_EQ(c.controller.profile.joints[1].range.min, -0.2);
  EXPECT_EQ(c.controller.profile.joints[0].range.max, 1.0);
  EXPECT_EQ(c.controller.profile.joints[0].safe, 0.5);
  EXPECT_EQ(c.controller.profile.safe_pose_speed, 0.2);
  EXPECT_EQ(c.can_hand.bus_off_recovery, BusOffRecovery::kManual);
  // Limits that cut the profile's safe pose clamp it, when no safe pose is configured.
  const HandServerConfig clamped = load_hand_server_config(
      file_with("clamp.yaml", "y_min_rad: [0.1, -0.2, 0, 0, -0.2, 0, 0, -0.2, 0, 0, -0.2, 0, 0]\n"),
      sah_profile());
  EXPECT_EQ(clamped.controller.profile.joints[0].safe, 0.1);
}

TEST(HandServerConfig, EveryRefusalNamesTheKeyAndWhatWasExpected) {
  EXPECT_NE(refusal("y_min_rad: [0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]\n", adapt_profile())
                .find("y_min_rad: got a value in rad, expected no rad key for hand profile 'adapt' "
                      "(motor units)"),
            std::string::npos)
      << refusal("y_min_rad: [0]\n", adapt_profile());
  EXPECT_NE(refusal("y_min_rad: [2, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]\n").find("y_min_rad[0]"),
            std::string::npos)
      << refusal("y_min_rad: [2, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]\n");
  const std::string outside = refusal("safe_pose_rad: [2, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]\n");
  EXPECT_NE(outside.find("safe_pose_rad[0]"), std::string::npos) << outside;
  EXPECT_NE(outside.find("(thumb_base)"), std::string::npos) << outside;
  const std::string unknown = refusal("command_timeout: 200\n");
  EXPECT_NE(unknown.find("hand_server.yaml"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("command_timeout"), std::string::npos) << unknown;
  const std::string range = refusal("heartbeat_period_ms: 500\n");
  EXPECT_NE(range.find("heartbeat_period_ms"), std::string::npos) << range;
  EXPECT_NE(refusal("bus_off_recovery: sometimes\n").find("bus_off_recovery"), std::string::npos);
  EXPECT_NE(refusal("can: {interface: carrier_pigeon}\n").find("can.interface"), std::string::npos)
      << refusal("can: {interface: carrier_pigeon}\n");
}

TEST(CommandSeqGaps, CountsTheNumbersSkippedBetweenValidCommands) {
  CommandSeqGaps g;
  g.on_valid(5);  // the first: nothing before it is known
  EXPECT_EQ(g.lost(), 0u);
  g.on_valid(6);
  g.on_valid(9);  // 7 and 8 lost
  EXPECT_EQ(g.lost(), 2u);
  g.on_valid(9);  // a repeat counts nothing
  g.on_valid(3);  // a restarted writer: the new reference
  g.on_valid(4);
  EXPECT_EQ(g.lost(), 2u);
  g.on_valid(14);
  EXPECT_EQ(g.lost(), 11u);
}

}  // namespace
}  // namespace teleop::hand
