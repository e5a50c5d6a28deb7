#pragma once
// Which CAN transport a component opens, and how.

#include <cstdint>
#include <memory>
#include <string>

#include "teleop/can/frame.hpp"

namespace teleop::can {

/// The two ends of the hand bus.
enum class BusEnd { kHost, kHand };

struct BusConfig {
  /// "udp": simulated CAN over UDP on 127.0.0.1, for machines without AF_CAN.
  std::string interface = "udp";
  /// UDP port of the host (hand server) end; 0: 47000 + 2 * DDS domain, so that pipelines on
  /// different domains never share a bus. The hand end listens on host_port + 1.
  int host_port = 0;
};

/// Opens the bus end `end` as configured. @throws ResourceError.
std::unique_ptr<Bus> open_bus(const BusConfig& config, BusEnd end, int dds_domain);

}  // namespace teleop::can
