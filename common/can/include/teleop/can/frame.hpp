#pragma once
// A classic CAN 2.0A frame (11-bit id, up to 8 data bytes) and the bus interface.

#include <array>
#include <cstdint>
#include <optional>
#include <string>

namespace teleop::can {

struct Frame {
  std::uint32_t id = 0;               // 11-bit standard identifier
  std::uint8_t dlc = 0;               // data length, 0..8
  std::array<std::uint8_t, 8> data{};
  std::int64_t stamp_ns = 0;          // receive time (CLOCK_REALTIME), 0 when not received
};

enum class SendStatus {
  kSent,
  kDropped,  // the transport could not take it (queue full after retries); counted by caller
  kError,    // the transport failed
};

/// A CAN bus endpoint. send() and receive() may be called from different threads.
class Bus {
 public:
  Bus() = default;
  Bus(const Bus&) = delete;
  Bus& operator=(const Bus&) = delete;
  virtual ~Bus() = default;

  [[nodiscard]] virtual SendStatus send(const Frame& frame) = 0;
  /// Waits up to `timeout_ms` for one frame; nullopt on timeout or on a malformed datagram.
  [[nodiscard]] virtual std::optional<Frame> receive(int timeout_ms) = 0;
  /// What this transport is, for logs and the demo summary.
  virtual std::string describe() const = 0;
};

}  // namespace teleop::can
