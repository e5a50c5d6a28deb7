#pragma once
// A classic CAN 2.0A frame (11-bit id, up to 8 data bytes), the controller's error frames,
// and the bus interface.

#include <linux/can/error.h>

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace teleop::can {

struct Frame {
  std::uint32_t id = 0;               // 11-bit standard identifier (data frames)
  std::uint8_t dlc = 0;               // data length, 0..8
  std::array<std::uint8_t, 8> data{};
  std::int64_t stamp_ns = 0;          // receive time (CLOCK_REALTIME; the kernel's for SocketCAN)
  /// Nonzero for an error frame from the controller: the CAN_ERR_* class bits of
  /// linux/can/error.h (CAN_ERR_BUSOFF, CAN_ERR_CRTL, CAN_ERR_TX_TIMEOUT, CAN_ERR_RESTARTED,
  /// ...), with details in `data` as the kernel gives them. id and dlc are then meaningless.
  std::uint32_t error_class = 0;

  bool is_error() const { return error_class != 0; }
  bool is_bus_off() const { return (error_class & CAN_ERR_BUSOFF) != 0; }
  bool is_restarted() const { return (error_class & CAN_ERR_RESTARTED) != 0; }
  bool is_error_passive() const {
    return (error_class & CAN_ERR_CRTL) != 0 &&
           (data[1] & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) != 0;
  }
};

/// The error classes a bus end subscribes to (CAN_RAW_ERR_FILTER for SocketCAN).
constexpr std::uint32_t kErrorClasses =
    CAN_ERR_TX_TIMEOUT | CAN_ERR_CRTL | CAN_ERR_BUSOFF | CAN_ERR_RESTARTED;

/// Data frame ids [first, last] a bus end receives; everything else is filtered out.
struct IdRange {
  std::uint32_t first;
  std::uint32_t last;
};

enum class SendStatus {
  kSent,
  kDropped,  // the transport could not take it (queue full after bounded retries); counted
  kError,    // the transport failed
};

/// Counts a bus end keeps. Read from any thread.
struct BusCounters {
  std::uint64_t sent = 0;
  std::uint64_t dropped = 0;    // TX queue full after retries (ENOBUFS/EAGAIN), or no peer
  std::uint64_t malformed = 0;  // received datagrams that were not frames
  std::uint64_t error_frames = 0;
};

/// A CAN bus endpoint. send() and receive() may be called from different threads.
class Bus {
 public:
  Bus() = default;
  Bus(const Bus&) = delete;
  Bus& operator=(const Bus&) = delete;
  virtual ~Bus() = default;

  [[nodiscard]] virtual SendStatus send(const Frame& frame) = 0;
  /// Waits up to `timeout_ms` for one frame (data or error); nullopt on timeout, or when
  /// what arrived was malformed or filtered out (counted).
  [[nodiscard]] virtual std::optional<Frame> receive(int timeout_ms) = 0;
  /// What this transport is, for logs and the demo summary.
  virtual std::string describe() const = 0;
  virtual BusCounters counters() const = 0;
};

}  // namespace teleop::can
