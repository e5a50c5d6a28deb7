#include "teleop/can/bus_config.hpp"

#include "teleop/can/codec.hpp"
#include "teleop/can/socketcan_bus.hpp"
#include "teleop/can/udp_loopback_bus.hpp"
#include "teleop/core/error.hpp"

namespace teleop::can {

std::vector<IdRange> accepted_ids(BusEnd end) {
  if (end == BusEnd::kHost) {
    // The host heartbeat too: another host's on the same bus is a fault (docs/can-protocol.md).
    return {{kStateBaseId, kStateBaseId + kMaxSegments - 1},
            {kHandHeartbeatId, kHandHeartbeatId},
            {kHostHeartbeatId, kHostHeartbeatId}};
  }
  return {{kCommandBaseId, kCommandBaseId + kMaxSegments - 1},
          {kHostHeartbeatId, kHostHeartbeatId}};
}

std::string missing_device_problem(const BusConfig& config) {
  if (config.interface != "auto" || config.device == kDefaultDevice ||
      socketcan_available(config.device)) {
    return {};
  }
  return "SocketCAN interface '" + config.device + "' does not exist (only the default " +
         std::string(kDefaultDevice) +
         " falls back to simulated CAN over UDP; interface: udp selects that bus)";
}

std::unique_ptr<Bus> open_bus(const BusConfig& config, BusEnd end, int dds_domain) {
  if (const std::string problem = missing_device_problem(config); !problem.empty()) {
    throw ResourceError("can.device: " + problem);
  }
  const bool socketcan = config.interface == "socketcan" ||
                         (config.interface == "auto" && socketcan_available(config.device));
  if (socketcan) return std::make_unique<SocketCanBus>(config.device, accepted_ids(end));
  if (config.interface != "udp" && config.interface != "auto") {
    throw ResourceError("CAN interface '" + config.interface +
                        "' is not one of auto, socketcan, udp");
  }
  const int host = config.host_port != 0 ? config.host_port : kUdpBasePort + 2 * dds_domain;
  const auto host_port = static_cast<std::uint16_t>(host);
  const auto hand_port = static_cast<std::uint16_t>(host + 1);
  if (end == BusEnd::kHost) {
    return std::make_unique<UdpLoopbackBus>(host_port, hand_port, accepted_ids(end));
  }
  return std::make_unique<UdpLoopbackBus>(hand_port, host_port, accepted_ids(end));
}

}  // namespace teleop::can
