#pragma once
// Which CAN transport a component opens, and how.

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "teleop/can/frame.hpp"

namespace teleop::can {

/// The default SocketCAN device: a virtual bus. Only this device, when it does not exist,
/// lets `auto` fall back to the UDP bus; a device named otherwise (can0: a real hand) must
/// exist.
inline constexpr std::string_view kDefaultDevice = "vcan0";

/// The two ends of the hand bus.
enum class BusEnd { kHost, kHand };

struct BusConfig {
  /// socketcan: Linux SocketCAN on `device`; udp: CAN SIMULATED over UDP on 127.0.0.1 (for
  /// kernels without AF_CAN); auto: socketcan when `device` exists, else udp if `device` is
  /// kDefaultDevice, else an error.
  std::string interface = "auto";
  /// SocketCAN interface. The default is a virtual bus, so that nothing drives a real hand
  /// on can0 unless the configuration names it.
  std::string device = "vcan0";
  /// UDP port of the host (hand server) end; 0: kUdpBasePort + 2 * DDS domain, so that
  /// pipelines on different domains never share a bus. The hand end listens on host_port + 1.
  int host_port = 0;
};

/// 6000..6465 for domains 0..232: below every Fast DDS port (7400 + 250 * domain + ...) and
/// below Linux's ephemeral range (32768..60999), where any process's outgoing UDP socket may
/// already hold a port (47000 + 2 * domain did collide so, with parallel tests).
constexpr int kUdpBasePort = 6000;

/// The ids each end receives (the other end's frames); see docs/can-protocol.md.
std::vector<IdRange> accepted_ids(BusEnd end);

/// Empty when `config` can be opened as far as its device goes; else what is wrong: `auto`
/// with a device other than kDefaultDevice that does not exist.
std::string missing_device_problem(const BusConfig& config);

/// Opens the bus end `end` as configured. @throws ResourceError (also for what
/// missing_device_problem() reports).
std::unique_ptr<Bus> open_bus(const BusConfig& config, BusEnd end, int dds_domain);

}  // namespace teleop::can
