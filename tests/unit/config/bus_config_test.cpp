// config::read_bus_config: the `can` section of teleop-hand-server and teleop-hand-sim.

#include "teleop/config/bus_config.hpp"

#include <gtest/gtest.h>

#include <string>

#include "teleop/core/error.hpp"

namespace teleop::config {
namespace {

/// Reads the `can` section of `text`; returns the ConfigError message, or "" when it loaded.
std::string read(const std::string& text, can::BusConfig& out) {
  try {
    ConfigNode root = ConfigNode::parse(text, "hand.yaml");
    read_bus_config(root.child("can"), out);
    root.finish();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ReadBusConfig, ReadsInterfaceAndHostPort) {
  can::BusConfig c;
  EXPECT_EQ(read("can:\n  interface: udp\n  host_port: 49100\n", c), "");
  EXPECT_EQ(c.interface, "udp");
  EXPECT_EQ(c.host_port, 49100);
}

TEST(ReadBusConfig, KeepsTheDefaultsWithoutACanSection) {
  can::BusConfig c;
  EXPECT_EQ(read("", c), "");
  EXPECT_EQ(c.interface, "auto");
  EXPECT_EQ(c.device, "vcan0");
  EXPECT_EQ(c.host_port, 0);
}

TEST(ReadBusConfig, ReadsASocketCanDevice) {
  can::BusConfig c;
  EXPECT_EQ(read("can: {interface: socketcan, device: can0}\n", c), "");
  EXPECT_EQ(c.interface, "socketcan");
  EXPECT_EQ(c.device, "can0");
}

TEST(ReadBusConfig, RefusesANamedDeviceThatDoesNotExistInsteadOfFallingBack) {
  can::BusConfig c;
  EXPECT_EQ(read("can: {device: teleopnone0}\n", c),
            "hand.yaml: can.device: got 'teleopnone0', which does not exist, expected an "
            "existing SocketCAN interface (only the default vcan0 falls back to simulated CAN "
            "over UDP; interface: udp selects it)");
  // The UDP bus chosen outright needs no device.
  EXPECT_EQ(read("can: {interface: udp, device: teleopnone0}\n", c), "");
}

TEST(ReadBusConfig, LetsTheDefaultDeviceFallBackToUdp) {
  can::BusConfig c;
  EXPECT_EQ(read("can: {interface: auto, device: vcan0}\n", c), "");
  EXPECT_EQ(c.device, "vcan0");
}

TEST(ReadBusConfig, RejectsAnUnknownInterface) {
  can::BusConfig c;
  EXPECT_EQ(read("can: {interface: serial}\n", c),
            "hand.yaml: can.interface: got 'serial', expected one of auto|socketcan|udp");
  EXPECT_EQ(c.interface, "auto");
}

TEST(ReadBusConfig, RejectsADeviceNameTooLongForLinux) {
  can::BusConfig c;
  EXPECT_EQ(read("can: {device: averyveryverylongname}\n", c),
            "hand.yaml: can.device: got 'averyveryverylongname', expected an interface name of 1 "
            "to 15 characters");
}

TEST(ReadBusConfig, RejectsAHostPortWithNoRoomForTheHandPort) {
  can::BusConfig c;
  EXPECT_EQ(read("can: {host_port: 65535}\n", c),
            "hand.yaml: can.host_port: got '65535', expected an integer in [0, 65534]");
  EXPECT_EQ(read("can: {host_port: -1}\n", c),
            "hand.yaml: can.host_port: got '-1', expected an integer in [0, 65534]");
}

TEST(ReadBusConfig, RejectsAnUnknownKey) {
  can::BusConfig c;
  EXPECT_EQ(read("can: {interface: udp, bitrate: 1000000}\n", c),
            "hand.yaml: can.bitrate: got an unknown key, expected one of the documented keys");
}

}  // namespace
}  // namespace teleop::config
