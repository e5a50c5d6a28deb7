#pragma once
// A CAN bus SIMULATED between two processes on this machine: each frame is one UDP datagram
// on 127.0.0.1. For machines whose kernel has no AF_CAN; it is not a CAN bus (no
// arbitration, no controller), and says so in describe(). The simulated hand can send
// simulated error frames over it, to exercise the host's bus-off handling.

#include <atomic>
#include <cstdint>
#include <vector>

#include "teleop/can/frame.hpp"

namespace teleop::can {

/// Datagram layout: id (u32 little-endian), dlc (u8), flags (u8: bit 0 error frame, then the
/// id field holds the error class), 2 zero bytes, 8 data bytes: 16 bytes.
constexpr std::size_t kUdpFrameSize = 16;

class UdpLoopbackBus final : public Bus {
 public:
  /// Binds 127.0.0.1:local_port and sends to 127.0.0.1:peer_port; receives only data frames
  /// whose id is in `accept` (all when empty) and every error frame.
  /// @throws ResourceError when the socket cannot be made or bound.
  UdpLoopbackBus(std::uint16_t local_port, std::uint16_t peer_port,
                 std::vector<IdRange> accept = {});
  ~UdpLoopbackBus() override;

  [[nodiscard]] SendStatus send(const Frame& frame) override;
  [[nodiscard]] std::optional<Frame> receive(int timeout_ms) override;
  std::string describe() const override;
  BusCounters counters() const override;

  /// Datagrams received that were not a valid frame.
  std::uint64_t malformed() const { return malformed_.load(); }

 private:
  bool accepted(std::uint32_t id) const;

  int fd_ = -1;
  std::uint16_t local_port_;
  std::uint16_t peer_port_;
  std::vector<IdRange> accept_;
  std::atomic<std::uint64_t> sent_{0}, dropped_{0}, malformed_{0}, error_frames_{0};
};

}  // namespace teleop::can
