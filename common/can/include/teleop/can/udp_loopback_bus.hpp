#pragma once
// A CAN bus emulated between two processes on this machine: each frame is one UDP datagram
// on 127.0.0.1. For machines whose kernel has no AF_CAN; it is not a CAN bus (no arbitration,
// no error frames), and says so in describe().

#include <atomic>
#include <cstdint>

#include "teleop/can/frame.hpp"

namespace teleop::can {

/// Datagram layout: id (u32 little-endian), dlc (u8), 3 zero bytes, 8 data bytes: 16 bytes.
constexpr std::size_t kUdpFrameSize = 16;

class UdpLoopbackBus final : public Bus {
 public:
  /// Binds 127.0.0.1:local_port and sends to 127.0.0.1:peer_port.
  /// @throws ResourceError when the socket cannot be made or bound.
  UdpLoopbackBus(std::uint16_t local_port, std::uint16_t peer_port);
  ~UdpLoopbackBus() override;

  [[nodiscard]] SendStatus send(const Frame& frame) override;
  [[nodiscard]] std::optional<Frame> receive(int timeout_ms) override;
  std::string describe() const override;

  /// Datagrams received that were not a valid frame.
  std::uint64_t malformed() const { return malformed_.load(); }

 private:
  int fd_ = -1;
  std::uint16_t local_port_;
  std::uint16_t peer_port_;
  std::atomic<std::uint64_t> malformed_{0};
};

}  // namespace teleop::can
