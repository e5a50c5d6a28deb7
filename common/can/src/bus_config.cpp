#include "teleop/can/bus_config.hpp"

#include "teleop/can/udp_loopback_bus.hpp"
#include "teleop/core/error.hpp"

namespace teleop::can {

std::unique_ptr<Bus> open_bus(const BusConfig& config, BusEnd end, int dds_domain) {
  if (config.interface != "udp") {
    throw ResourceError("CAN interface '" + config.interface +
                        "' is not supported by this build (supported: udp)");
  }
  const int host = config.host_port != 0 ? config.host_port : 47000 + 2 * dds_domain;
  const auto host_port = static_cast<std::uint16_t>(host);
  const auto hand_port = static_cast<std::uint16_t>(host + 1);
  if (end == BusEnd::kHost) return std::make_unique<UdpLoopbackBus>(host_port, hand_port);
  return std::make_unique<UdpLoopbackBus>(hand_port, host_port);
}

}  // namespace teleop::can
