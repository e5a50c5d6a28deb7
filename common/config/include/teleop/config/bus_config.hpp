#pragma once
// Reads the `can` section shared by teleop-hand-server and teleop-hand-sim.

#include "teleop/can/bus_config.hpp"
#include "teleop/config/config_node.hpp"

namespace teleop::config {

/// can: { interface: auto|socketcan|udp, device: vcan0, host_port: 0 }
/// @throws ConfigError also for `auto` with a device other than the default vcan0 that does
/// not exist (can::missing_device_problem()).
void read_bus_config(ConfigNode can_section, can::BusConfig& out);

}  // namespace teleop::config
