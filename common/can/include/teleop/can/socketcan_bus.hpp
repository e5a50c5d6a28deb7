#pragma once
// A real CAN bus through Linux SocketCAN: a CAN_RAW socket bound to an interface (can0 for a
// PEAK or Kvaser adapter, vcan0 for a virtual bus).
//  - non-blocking, waited on with poll();
//  - CAN_RAW_FILTER: only the protocol's ids reach this end;
//  - CAN_RAW_ERR_FILTER: bus-off, controller problems (error passive), TX timeouts and
//    restarts arrive as error frames (Frame::error_class);
//  - ENOBUFS/EAGAIN on send (the kernel's TX queue holds 10 frames by default): a bounded
//    retry, then the frame is dropped and counted, never blocking the caller for long;
//  - kernel receive timestamps (SO_TIMESTAMPNS) in Frame::stamp_ns.

#include <atomic>
#include <string>
#include <vector>

#include "teleop/can/frame.hpp"

namespace teleop::can {

/// True when `interface` exists on this host and this kernel has AF_CAN.
bool socketcan_available(const std::string& interface);

class SocketCanBus final : public Bus {
 public:
  /// @throws ResourceError naming the interface and the reason (no AF_CAN, no such device).
  SocketCanBus(const std::string& interface, const std::vector<IdRange>& accept);
  ~SocketCanBus() override;

  [[nodiscard]] SendStatus send(const Frame& frame) override;
  [[nodiscard]] std::optional<Frame> receive(int timeout_ms) override;
  std::string describe() const override;
  BusCounters counters() const override;

 private:
  int fd_ = -1;
  std::string interface_;
  std::atomic<std::uint64_t> sent_{0}, dropped_{0}, malformed_{0}, error_frames_{0};
};

}  // namespace teleop::can
