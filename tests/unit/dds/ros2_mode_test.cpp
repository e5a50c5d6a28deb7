// The ROS 2 mode's switch: TELEOP_ROS2 in the environment wins over the participant
// profile's teleop.ros2 property; anything but the documented values is refused by name.

#include <gtest/gtest.h>

#include <cstdlib>

#include "teleop/dds/participant.hpp"

namespace teleop::dds {
namespace {

fdds::DomainParticipantQos with_property(const char* value) {
  fdds::DomainParticipantQos qos;
  if (value != nullptr) qos.properties().properties().emplace_back("teleop.ros2", value);
  return qos;
}

class Ros2ModeTest : public ::testing::Test {
 protected:
  void SetUp() override { unsetenv("TELEOP_ROS2"); }
  void TearDown() override { unsetenv("TELEOP_ROS2"); }
};

TEST_F(Ros2ModeTest, OffByDefault) { EXPECT_FALSE(ros2_mode(with_property(nullptr), "f.xml")); }

TEST_F(Ros2ModeTest, TheProfilePropertySwitchesIt) {
  for (const char* on : {"1", "true", "on"}) EXPECT_TRUE(ros2_mode(with_property(on), "f.xml"));
  for (const char* off : {"0", "false", "off"})
    EXPECT_FALSE(ros2_mode(with_property(off), "f.xml"));
}

TEST_F(Ros2ModeTest, TheEnvironmentWins) {
  setenv("TELEOP_ROS2", "1", 1);
  EXPECT_TRUE(ros2_mode(with_property(nullptr), "f.xml"));
  EXPECT_TRUE(ros2_mode(with_property("false"), "f.xml"));
  setenv("TELEOP_ROS2", "off", 1);
  EXPECT_FALSE(ros2_mode(with_property("true"), "f.xml"));
}

TEST_F(Ros2ModeTest, OddValuesAreRefusedByName) {
  try {
    ros2_mode(with_property("yes"), "my.xml: participant profile teleop_participant");
    FAIL() << "accepted teleop.ros2 = yes";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), "my.xml: participant profile teleop_participant");
    EXPECT_EQ(e.key(), "teleop.ros2");
    EXPECT_NE(std::string(e.what()).find("yes"), std::string::npos);
  }
  setenv("TELEOP_ROS2", "2", 1);
  try {
    ros2_mode(with_property("true"), "my.xml");
    FAIL() << "accepted TELEOP_ROS2=2";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "TELEOP_ROS2");
  }
}

TEST_F(Ros2ModeTest, AParticipantNamesItsTopicsAsRos2Does) {
  setenv("TELEOP_ROS2", "1", 1);
  Participant ros({0, "", "ros2-mode-test"});
  EXPECT_TRUE(ros.ros2());
  EXPECT_EQ(ros.wire_topic(kHandState.name), "rt/teleop/hand/state");
}

}  // namespace
}  // namespace teleop::dds
