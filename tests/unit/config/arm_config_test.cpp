// load_arm_server_config: the shipped FR3 and TX90 files, and the errors for bad arm files.

#include "teleop/config/arm_config.hpp"

#include <gtest/gtest.h>

#include <string>

#include "teleop/core/error.hpp"
#include "teleop/kinematics/models.hpp"
#include "temp_dir.hpp"

namespace teleop::config {
namespace {

std::string shipped(const std::string& name) {
  return std::string(TELEOP_SOURCE_DIR) + "/config/arm/" + name;
}

class ArmConfigTest : public teleop::test::TempDirTest {
 protected:
  /// The message loading `yaml` gives, after the file's path.
  std::string message_for(const std::string& yaml) const {
    const std::string path = write_file("bad.yaml", yaml);
    try {
      (void)load_arm_server_config(path);
    } catch (const ConfigError& e) {
      const std::string what = e.what();
      return what.rfind(path + ": ", 0) == 0 ? what.substr(path.size() + 2) : what;
    }
    return "(no ConfigError thrown)";
  }
};

TEST_F(ArmConfigTest, DefaultsAreTheFr3) {
  const ArmServerConfig c = load_arm_server_config("");
  EXPECT_EQ(c.arm.name, "fr3");
  EXPECT_EQ(c.arm.dof(), 7);
  EXPECT_EQ(c.home, kinematics::franka_fr3_home());
  EXPECT_EQ(c.posture, c.home);
  EXPECT_EQ(c.rate_hz, 1000.0);
}

TEST_F(ArmConfigTest, TheShippedFr3FileHoldsExactlyTheBuiltInDefaults) {
  EXPECT_TRUE(load_arm_server_config(shipped("fr3.yaml")) == ArmServerConfig{});
}

TEST_F(ArmConfigTest, TheShippedTx90FileHoldsTheBuiltInTx90Model) {
  const ArmServerConfig c = load_arm_server_config(shipped("tx90.yaml"));
  ArmServerConfig expected;
  expected.arm = kinematics::staubli_tx90();
  expected.home = kinematics::staubli_tx90_home();
  expected.posture = expected.home;
  expected.workspace_min = Eigen::Vector3d(0.0, -0.9, 0.0);
  expected.workspace_max = Eigen::Vector3d(1.0, 0.9, 1.4);
  EXPECT_TRUE(c == expected);
  EXPECT_EQ(c.arm.convention, kinematics::DhConvention::kStandard);
}

TEST_F(ArmConfigTest, AnEmptyFileGivesTheDefaults) {
  EXPECT_TRUE(load_arm_server_config(write_file("empty.yaml", "")) == ArmServerConfig{});
}

TEST_F(ArmConfigTest, ComparesConfigsFieldByField) {
  ArmServerConfig b;
  EXPECT_TRUE(b == ArmServerConfig{});
  b.arm.joints[3].a = 0.08;
  EXPECT_FALSE(b == ArmServerConfig{});
  b = ArmServerConfig{};
  b.arm.limits[5].qd_max = 4.0;
  EXPECT_FALSE(b == ArmServerConfig{});
  b = ArmServerConfig{};
  b.ik.damping_max = 0.1;
  EXPECT_FALSE(b == ArmServerConfig{});
}

TEST_F(ArmConfigTest, ReadsAThreeJointArmGivenInFull) {
  const ArmServerConfig c = load_arm_server_config(write_file(
      "planar.yaml",
      "arm:\n"
      "  name: planar3\n"
      "  convention: standard\n"
      "  dh: {a_m: [0.3, 0.3, 0.1], alpha_rad: [0, 0, 0], d_m: [0, 0, 0], "
      "theta_offset_rad: [0, 0, 0]}\n"
      "  limits: {q_min_rad: [-1, -1, -1], q_max_rad: [1, 1, 1], qd_max_rad_s: [2, 2, 2]}\n"
      "  home_rad: [0.1, 0.2, 0.3]\n"));
  EXPECT_EQ(c.arm.dof(), 3);
  EXPECT_EQ(c.arm.joints[2].a, 0.1);
  EXPECT_EQ(c.posture, c.home);
  EXPECT_DOUBLE_EQ(kinematics::forward_kinematics(c.arm, Eigen::Vector3d::Zero()).translation().x(),
                   0.7);
}

TEST_F(ArmConfigTest, RejectsAnotherJointCountWithoutEveryList) {
  EXPECT_EQ(message_for("arm: {dh: {a_m: [0.3, 0.3]}}\n"),
            "arm.dh.alpha_rad: got nothing, expected a list of 2 values (the arm has 2 joints)");
}

// Lengths near 1e308 gave inf and NaN flange poses from an accepted config (found by
// tests/fuzz/arm_config_fuzz).
TEST_F(ArmConfigTest, RejectsLengthsBeyondTenMetres) {
  EXPECT_EQ(message_for("arm: {dh: {a_m: [1.7e308, 1.7e308, 0, 0.0825, -0.0825, 0, 0.088]}}\n"),
            "arm.dh.a_m[0]: got '1.7e308', expected a number in [-10, 10]");
  EXPECT_EQ(message_for("arm: {dh: {d_m: [0.333, 0, 0.316, 0, 11, 0, 0]}}\n"),
            "arm.dh.d_m[4]: got '11', expected a number in [-10, 10]");
  EXPECT_EQ(message_for("arm: {flange_xyz_m: [0, 0, -20]}\n"),
            "arm.flange_xyz_m[2]: got '-20', expected a number in [-10, 10]");
}

TEST_F(ArmConfigTest, RejectsAListOfTheWrongLength) {
  EXPECT_EQ(message_for("arm: {limits: {qd_max_rad_s: [1, 2, 3]}}\n"),
            "arm.limits.qd_max_rad_s: got a list of 3, expected a list of 7 elements");
}

TEST_F(ArmConfigTest, RejectsALowerLimitNotBelowTheUpper) {
  EXPECT_EQ(message_for("arm: {limits: {q_min_rad: [-2.7437, -1.7837, -2.9007, -3.0421, "
                        "-2.8065, 0.5445, 5]}}\n"),
            "arm.limits.q_min_rad[6]: got '5', expected less than q_max_rad[6] (3.0159)");
}

TEST_F(ArmConfigTest, RejectsANonPositiveVelocityLimit) {
  EXPECT_EQ(message_for("arm: {limits: {qd_max_rad_s: [1, 1, 1, 0, 1, 1, 1]}}\n"),
            "arm.limits.qd_max_rad_s[3]: got '0', expected a number > 0");
}

TEST_F(ArmConfigTest, RejectsAHomeOutsideTheLimits) {
  EXPECT_EQ(message_for("arm: {home_rad: [0, 0, 0, 0, 0, 0, 0]}\n"),
            "arm.home_rad[3]: got '0', expected within the joint's limits [-3.0421, -0.1518]");
}

TEST_F(ArmConfigTest, RejectsAnUnknownConvention) {
  EXPECT_EQ(message_for("arm: {convention: craig}\n"),
            "arm.convention: got 'craig', expected one of modified|standard");
}

TEST_F(ArmConfigTest, RejectsAnEmptyWorkspaceBox) {
  EXPECT_EQ(message_for("workspace_min_m: [0, 0, 2]\n"),
            "workspace_min_m: got a box with min >= max on axis 2, expected workspace_min_m < "
            "workspace_max_m on every axis");
}

TEST_F(ArmConfigTest, RejectsUnknownKeysInEverySection) {
  EXPECT_EQ(message_for("speed: 1\n"),
            "speed: got an unknown key, expected one of the documented keys");
  EXPECT_EQ(message_for("arm: {dh: {b_m: [1]}}\n"),
            "arm.dh.b_m: got an unknown key, expected one of the documented keys");
  EXPECT_EQ(message_for("ik: {gain: 1}\n"),
            "ik.gain: got an unknown key, expected one of the documented keys");
}

TEST_F(ArmConfigTest, RejectsAnIkValueOutOfRange) {
  EXPECT_EQ(message_for("ik: {damping_max: 2}\n"),
            "ik.damping_max: got '2', expected a number in [0, 1]");
}

}  // namespace
}  // namespace teleop::config
