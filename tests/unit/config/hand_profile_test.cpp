// Hand profile files: the shipped config/hands/*.yaml equal the built-in profiles, every rule
// of a profile is refused with file, key, value and expectation, and --hand resolves a
// built-in name or a file.

#include "teleop/config/hand_profile.hpp"

#include <gtest/gtest.h>

#include <string>

#include "teleop/core/error.hpp"
#include "temp_dir.hpp"

namespace teleop::config {
namespace {

std::string shipped(const std::string& name) {
  return std::string(TELEOP_SOURCE_DIR) + "/config/hands/" + name;
}

// A valid three-joint profile; the tests below break one thing in it at a time.
const std::string kSmall =
    "name: lab_gripper\n"
    "id: 7\n"
    "units: motor\n"
    "can_scale: 1.0e-4\n"
    "safe_pose_speed: 0.2\n"
    "modes: [gesture]\n"
    "joints: [finger_a, finger_b, spread]\n"
    "min: [0, 0, 0.1]\n"
    "max: [1, 1, 0.9]\n"
    "safe_pose: [0, 0, 0.5]\n"
    "max_speed: [1, 1, 0.5]\n";

std::string replaced(const std::string& key, const std::string& line) {
  std::string s = kSmall;
  const std::size_t at = s.find(key + ":");
  EXPECT_NE(at, std::string::npos) << key;
  const std::size_t end = s.find('\n', at);
  return s.replace(at, end - at, line);
}

class HandProfileTest : public teleop::test::TempDirTest {
 protected:
  /// The message loading `yaml` gives, after the file's path.
  std::string message_for(const std::string& yaml) const {
    const std::string path = write_file("bad.yaml", yaml);
    try {
      (void)load_hand_profile(path);
    } catch (const ConfigError& e) {
      const std::string what = e.what();
      return what.rfind(path + ": ", 0) == 0 ? what.substr(path.size() + 2) : what;
    }
    return "(no ConfigError thrown)";
  }
};

TEST_F(HandProfileTest, TheShippedSahFileIsTheBuiltInSahProfile) {
  const hand::HandProfile p = load_hand_profile(shipped("sah.yaml"));
  EXPECT_TRUE(p == hand::sah_profile()) << p.describe();
  EXPECT_EQ(p.joint_count(), hand::kSahJointCount);
}

TEST_F(HandProfileTest, TheBuiltInSahProfileIsTheSahTablesOfTheMapping) {
  const hand::HandProfile p = hand::sah_profile();
  const auto ranges = hand::sah_joint_ranges();
  ASSERT_EQ(p.joint_count(), hand::kSahJointCount);
  for (std::size_t j = 0; j < hand::kSahJointCount; ++j) {
    EXPECT_EQ(p.joints[j].name, hand::sah_joint_name(j));
    EXPECT_EQ(p.joints[j].range, ranges[j]) << p.joints[j].name;
    EXPECT_EQ(p.joints[j].safe, 0.0);
  }
  EXPECT_EQ(p.units, hand::JointUnits::kRad);
  EXPECT_EQ(p.can_scale, can::kJointUnitRad);
}

TEST_F(HandProfileTest, TheShippedAdaptFileIsTheBuiltInAdaptProfile) {
  const hand::HandProfile p = load_hand_profile(shipped("adapt.yaml"));
  EXPECT_TRUE(p == hand::adapt_profile()) << p.describe();
  EXPECT_EQ(p.joint_count(), 12u);
  EXPECT_EQ(p.units, hand::JointUnits::kMotor);
  EXPECT_EQ(p.id, hand::kAdaptProfileId);
  EXPECT_TRUE(p.accepts(hand::CommandMode::kGesture));
  EXPECT_FALSE(p.accepts(hand::CommandMode::kJoint));
}

TEST_F(HandProfileTest, EveryBuiltInProfilePassesItsOwnChecks) {
  EXPECT_FALSE(hand::check_hand_profile(hand::sah_profile()).has_value());
  EXPECT_FALSE(hand::check_hand_profile(hand::adapt_profile()).has_value());
}

TEST_F(HandProfileTest, ReadsALabsOwnProfile) {
  const hand::HandProfile p = load_hand_profile(write_file("lab.yaml", kSmall));
  EXPECT_EQ(p.name, "lab_gripper");
  EXPECT_EQ(p.id, 7);
  EXPECT_EQ(p.joint_count(), 3u);
  EXPECT_EQ(p.joints[2].name, "spread");
  EXPECT_EQ(p.joints[2].range, (hand::Range{0.1, 0.9}));
  EXPECT_EQ(p.joints[2].safe, 0.5);
  EXPECT_EQ(p.joints[2].max_speed, 0.5);
  EXPECT_EQ(p.time_constant_ms, 0.0);  // optional
  EXPECT_EQ(p.describe(), "'lab_gripper' (id 7: 3 joints in motor units, modes gesture)");
}

TEST_F(HandProfileTest, RefusesAnUnknownKey) {
  EXPECT_EQ(message_for(kSmall + "colour: red\n"),
            "colour: got an unknown key, expected one of the documented keys");
}

TEST_F(HandProfileTest, RefusesAMissingKey) {
  EXPECT_EQ(message_for(replaced("max_speed", "")),
            "max_speed: got nothing, expected a list of 3 numbers, one per joint");
  EXPECT_EQ(message_for(replaced("id", "")),
            "id: got nothing, expected the profile id the hand announces, an integer in [1, 255]");
}

TEST_F(HandProfileTest, RefusesAListOfAnotherLengthThanTheJoints) {
  EXPECT_EQ(message_for(replaced("max", "max: [1, 1]")),
            "max: got a list of 2, expected a list of 3 elements");
  EXPECT_EQ(message_for(replaced("safe_pose", "safe_pose: [0, 0, 0.5, 0]")),
            "safe_pose: got a list of 4, expected a list of 3 elements");
}

TEST_F(HandProfileTest, RefusesNoJointsOrMoreThanTheBusCarries) {
  EXPECT_EQ(message_for(replaced("joints", "joints: []")),
            "joints: got a list of 0, expected a list of 1 to 16 joints");
  std::string many = "joints: [";
  for (int j = 0; j < 17; ++j) many += (j ? ", j" : "j") + std::to_string(j);
  EXPECT_EQ(message_for(replaced("joints", many + "]")),
            "joints: got a list of 17, expected a list of 1 to 16 joints");
}

TEST_F(HandProfileTest, RefusesMinNotBelowMax) {
  EXPECT_EQ(message_for(replaced("min", "min: [0, 1, 0.1]")),
            "min[1]: got '1', expected a number less than max[1] (1)");
}

TEST_F(HandProfileTest, RefusesASafePoseOutsideTheLimits) {
  EXPECT_EQ(message_for(replaced("safe_pose", "safe_pose: [0, 0, 0.95]")),
            "safe_pose[2]: got '0.95', expected a value within [0.1, 0.9] (min[2], max[2] of "
            "spread)");
}

TEST_F(HandProfileTest, RefusesMotorCommandsBeyondZeroToOne) {
  EXPECT_EQ(message_for(replaced("max", "max: [1, 1.5, 0.9]")),
            "max[1]: got '1.5', expected a motor command within [0, 1] (units: motor)");
}

TEST_F(HandProfileTest, RefusesLimitsTheCanScaleCannotCarry) {
  std::string rad = replaced("units", "units: rad");
  rad.replace(rad.find("max: [1, 1, 0.9]"), 16, "max: [1, 4, 0.9]");
  EXPECT_EQ(message_for(rad),
            "max[1]: got '4', expected within +-3.2767 (32767 counts of can_scale 1e-04)");
  rad.replace(rad.find("can_scale: 1.0e-4"), 17, "can_scale: 1.0e-3");
  const std::string path = write_file("coarse.yaml", rad);
  EXPECT_EQ(load_hand_profile(path).joints[1].range.max, 4.0);
}

TEST_F(HandProfileTest, RefusesBadNamesModesIdsAndSpeeds) {
  EXPECT_EQ(message_for(replaced("joints", "joints: [finger_a, finger_a, spread]")),
            "joints[1]: got 'finger_a', expected a name no other joint has");
  EXPECT_EQ(message_for(replaced("joints", "joints: [finger_a, Finger-B, spread]")),
            "joints[1]: got 'Finger-B', expected a snake_case name of 1 to 32 characters (a-z, "
            "0-9, _)");
  EXPECT_EQ(message_for(replaced("modes", "modes: [gesture, grasp]")),
            "modes[1]: got 'grasp', expected one of joint|pose|gesture|direct");
  EXPECT_EQ(message_for(replaced("modes", "modes: [gesture, gesture]")),
            "modes[1]: got 'gesture', expected each mode once");
  EXPECT_EQ(message_for(replaced("modes", "modes: []")),
            "modes: got an empty list, expected at least one mode");
  EXPECT_EQ(message_for(replaced("id", "id: 0")), "id: got '0', expected an integer in [1, 255]");
  EXPECT_EQ(message_for(replaced("id", "id: 256")),
            "id: got '256', expected an integer in [1, 255]");
  EXPECT_EQ(message_for(replaced("max_speed", "max_speed: [1, 0, 1]")),
            "max_speed[1]: got '0', expected a number > 0");
  EXPECT_EQ(message_for(replaced("can_scale", "can_scale: -1")),
            "can_scale: got '-1', expected a number > 0");
  EXPECT_EQ(message_for(replaced("units", "units: deg")),
            "units: got 'deg', expected one of rad|motor");
  EXPECT_EQ(message_for(replaced("min", "min: [0, .nan, 0.1]")),
            "min[1]: got '.nan', expected a finite number");
}

TEST_F(HandProfileTest, ResolvesABuiltInNameAFileOrNothing) {
  EXPECT_TRUE(resolve_hand_profile("") == hand::sah_profile());
  EXPECT_TRUE(resolve_hand_profile("sah") == hand::sah_profile());
  EXPECT_TRUE(resolve_hand_profile("adapt") == hand::adapt_profile());
  EXPECT_EQ(resolve_hand_profile(write_file("lab.yaml", kSmall)).name, "lab_gripper");
  try {
    (void)resolve_hand_profile("shadow");
    ADD_FAILURE() << "an unknown name was accepted";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(),
                 "command line: --hand: got 'shadow', expected a built-in hand profile (sah, "
                 "adapt) or a profile file (config/hands/*.yaml)");
  }
  EXPECT_THROW((void)resolve_hand_profile((dir_ / "missing.yaml").string()), ConfigError);
}

}  // namespace
}  // namespace teleop::config
