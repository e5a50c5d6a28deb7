// The hand server's choice of hardware (docs/hardware.md): the `hardware:` section of a hand
// profile file names the backend, its own section configures it, and every bad value is
// refused naming the file and the key. The shipped profiles load with their sections.

#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "teleop/config/hand_profile.hpp"
#include "teleop/core/error.hpp"
#include "teleop/hand_backends/hand_backends.hpp"

namespace {

using namespace teleop;
using namespace teleop::hand_backends;

std::string shipped(const std::string& name) {
  return std::string(TELEOP_SOURCE_DIR) + "/config/hands/" + name;
}

/// adapt.yaml (a CAN hand, no hardware: section) with `hardware_yaml` appended.
std::string adapt_with(const std::string& name, const std::string& hardware_yaml) {
  const std::string path = ::testing::TempDir() + name;
  std::ifstream in(shipped("adapt.yaml"));
  std::ofstream out(path);
  out << in.rdbuf() << "\n" << hardware_yaml;
  return path;
}

/// The ConfigError's text, or "" when `f` did not throw one.
template <typename F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(HandBackends, ABuiltInProfileOrAFileWithoutHardwareIsACanHand) {
  EXPECT_EQ(read_hand_hardware("", hand::sah_profile()).backend, HandBackend::kCan);
  const hand::HandProfile adapt = config::load_hand_profile(shipped("adapt.yaml"));
  EXPECT_EQ(read_hand_hardware(shipped("adapt.yaml"), adapt).backend, HandBackend::kCan);
  EXPECT_EQ(config::hand_profile_file("adapt"), "");
  EXPECT_EQ(config::hand_profile_file(""), "");
  EXPECT_EQ(config::hand_profile_file(shipped("leap.yaml")), shipped("leap.yaml"));
}

TEST(HandBackends, TheShippedServoProfilesLoadWholeAndNameTheDynamixelBackend) {
  for (const char* name : {"leap.yaml", "adapt_dynamixel.yaml"}) {
    const hand::HandProfile p = config::load_hand_profile(shipped(name));
    const HandHardwareChoice c = read_hand_hardware(shipped(name), p);
    EXPECT_EQ(c.backend, HandBackend::kDynamixel) << name;
    EXPECT_EQ(c.dynamixel.joints.size(), p.joint_count()) << name;
    // Constructed, nothing opened: activate() opens the port.
    const auto hw = make_hand_hardware(c, p, {});
    EXPECT_NE(hw->describe().find("Dynamixel chain on"), std::string::npos) << hw->describe();
  }
}

TEST(HandBackends, TheShippedRos2ControlProfileIsTheSahsJointsOnTheHandsOwnTopics) {
  const hand::HandProfile p = config::load_hand_profile(shipped("sah_ros2_control.yaml"));
  const hand::HandProfile sah = config::load_hand_profile(shipped("sah.yaml"));
  ASSERT_EQ(p.joint_count(), sah.joint_count());
  for (std::size_t j = 0; j < p.joint_count(); ++j) {
    EXPECT_EQ(p.joints[j].name, sah.joints[j].name);
    EXPECT_EQ(p.joints[j].range.min, sah.joints[j].range.min);
    EXPECT_EQ(p.joints[j].range.max, sah.joints[j].range.max);
  }
  const HandHardwareChoice c = read_hand_hardware(shipped("sah_ros2_control.yaml"), p);
  ASSERT_EQ(c.backend, HandBackend::kRos2Control);
  EXPECT_EQ(c.ros2_control.command_topic(), "/hand_position_controller/commands");
  EXPECT_EQ(c.ros2_control.joint_states_topic, "/hand/joint_states");
  const auto hw = make_hand_hardware(c, p, {});  // constructed, nothing opened
  EXPECT_NE(hw->describe().find("13 joints thumb_base..ring_medium"), std::string::npos)
      << hw->describe();
}

TEST(HandBackends, TheDeviceOptionReplacesTheProfilesPort) {
  const hand::HandProfile p = config::load_hand_profile(shipped("leap.yaml"));
  HandBackendOptions options;
  options.device = "/dev/serial/by-id/usb-test-port0";
  const auto hw = make_hand_hardware(read_hand_hardware(shipped("leap.yaml"), p), p, options);
  EXPECT_NE(hw->describe().find("/dev/serial/by-id/usb-test-port0"), std::string::npos)
      << hw->describe();
}

TEST(HandBackends, AnExplicitCanBackendNeedsNoSection) {
  const std::string f = adapt_with("can.yaml", "hardware:\n  backend: can\n");
  const hand::HandProfile p = config::load_hand_profile(f);
  EXPECT_EQ(read_hand_hardware(f, p).backend, HandBackend::kCan);
}

TEST(HandBackends, ARos2ControlHandTakesTheProfilesJointNamesByDefault) {
  const std::string f = adapt_with(
      "ros2.yaml",
      "hardware:\n  backend: ros2_control\n  ros2_control:\n    controller: forward_position\n"
      "    controller_name: hand_controller\n");
  const hand::HandProfile p = config::load_hand_profile(f);
  const HandHardwareChoice c = read_hand_hardware(f, p);
  ASSERT_EQ(c.backend, HandBackend::kRos2Control);
  EXPECT_EQ(c.ros2_control.controller_name, "hand_controller");
  std::vector<std::string> names;
  for (const auto& j : p.joints) names.push_back(j.name);
  EXPECT_EQ(c.ros2_control.joints, names);  // none given: the profile's
}

TEST(HandBackends, BadSectionsAreRefusedNamingFileAndKey) {
  struct Case {
    const char* name;
    const char* yaml;
    const char* key;  // in the error text
  };
  const Case cases[] = {
      {"unknown_backend.yaml", "hardware:\n  backend: ethercat\n", "hardware.backend"},
      {"no_section.yaml", "hardware:\n  backend: dynamixel\n", "hardware.dynamixel"},
      {"other_section.yaml",
       "hardware:\n  backend: can\n  dynamixel:\n    ids: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12]\n",
       "hardware.dynamixel"},
      {"unknown_key.yaml", "hardware:\n  backend: can\n  baud: 1000000\n", "hardware.baud"},
      {"too_few_ids.yaml", "hardware:\n  backend: dynamixel\n  dynamixel:\n    ids: [1, 2, 3]\n",
       "hardware.dynamixel.ids"},
  };
  for (const Case& c : cases) {
    const std::string f = adapt_with(c.name, c.yaml);
    const hand::HandProfile p = config::load_hand_profile(f);
    const std::string e = error_of([&] { (void)read_hand_hardware(f, p); });
    EXPECT_NE(e.find(c.name), std::string::npos) << c.name << ": " << e;
    EXPECT_NE(e.find(c.key), std::string::npos) << c.name << ": " << e;
  }
  // Not a mapping: the profile loader refuses it already.
  const std::string f = adapt_with("scalar.yaml", "hardware: 5\n");
  const std::string e = error_of([&] { (void)config::load_hand_profile(f); });
  EXPECT_NE(e.find("hardware"), std::string::npos) << e;
}

}  // namespace
