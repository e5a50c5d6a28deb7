#pragma once
// A CyberGlove on a serial port: connects (stops any stream, checks the glove is in its
// interface unit, asks its sensor count and hand, turns the status byte on, starts the
// stream or polls), then hands out whole, checked records. It never retries by itself and
// never sleeps for long: the caller (teleop-glove) owns the loop, the reconnects and the
// logging, so that a stop request is always seen within one read timeout.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "teleop/gloves/cyberglove.hpp"
#include "teleop/gloves/serial_port.hpp"

namespace teleop::gloves {

struct CyberGloveOptions {
  std::string device = "/dev/ttyUSB0";
  int baud = 115200;
  /// stream: the glove sends records at rate_hz by itself ('T', then 'S'); poll: one 'G' a
  /// read, so the caller's loop sets the rate.
  bool stream = true;
  double rate_hz = 100.0;
  /// Longest wait for a reply while connecting, ms.
  int reply_timeout_ms = 300;
  /// Which glove sensor feeds each project channel; empty: default_channel_map(sensors).
  std::optional<ChannelMap> channel_map;
};

/// What the glove said about itself.
struct CyberGloveInfo {
  int sensors = 0;         // ?S: 18 or 22
  bool right_hand = true;  // ?R
  std::uint8_t glove_status = 0;  // ?G: 3 = initialised and connected
  double stream_rate_hz = 0.0;    // the rate set with 'T' (stream mode), Hz
};

/// Counts since construction, for the summary.
struct CyberGloveCounters {
  std::uint64_t records = 0;      // whole, checked records handed out
  std::uint64_t garbled = 0;      // frames that were not a record (header, length, tail)
  std::uint64_t overlong = 0;     // runs of bytes with no NUL, thrown away
  std::uint64_t glove_out = 0;    // records saying the glove is out of its unit
  std::uint64_t sample_errors = 0;
};

class CyberGloveDriver {
 public:
  explicit CyberGloveDriver(CyberGloveOptions options);

  /// Opens the port and talks to the glove. @throws ResourceError naming the device and what
  /// failed (no such device, no reply: not a CyberGlove or another baud rate, the glove not
  /// in its unit, an unknown sensor count, a channel map that does not fit).
  CyberGloveInfo connect();
  bool connected() const { return port_ != nullptr; }
  /// Closes the port (the device went away, or before a reconnect).
  void close();

  enum class Read {
    kRecord,   // `out` holds a new record's channels, a sample of model()
    kGloveOut, // a record said the glove is out of its interface unit: nothing to publish
    kTimeout,  // nothing whole within the timeout
    kGone,     // the device went away: close() and connect() again later
  };
  /// Waits at most timeout_ms for the next record (poll mode: asks for it first).
  Read read(std::vector<double>& out, int timeout_ms);

  const CyberGloveCounters& counters() const { return counters_; }
  const CyberGloveInfo& info() const { return info_; }
  const ChannelMap& channel_map() const { return map_; }
  /// The model of the samples read() gives, once connected: cyberglove_raw18 for a glove
  /// (or a map) without the DIP sensors, cyberglove_raw22 otherwise.
  GloveKind model() const { return channel_map_model(map_); }
  /// Why the last kGone happened, for a log line.
  std::string gone_reason() const;

 private:
  /// Sends `command` and waits for the frame `accept` takes; throws ResourceError naming
  /// `what` on an error reply, a timeout or a write that fails.
  template <typename Accept>
  std::vector<std::uint8_t> exchange(const std::vector<std::uint8_t>& command,
                                     const std::string& what, Accept accept);
  /// Reads and drops whatever the glove is still sending, until `quiet_ms` pass silent.
  void drain(int quiet_ms, int max_ms);

  CyberGloveOptions options_;
  std::unique_ptr<SerialPort> port_;
  FrameSplitter splitter_;
  std::vector<std::vector<std::uint8_t>> frames_;  // split, not yet judged
  std::size_t next_frame_ = 0;
  std::vector<std::uint8_t> bytes_;
  CyberGloveInfo info_;
  ChannelMap map_{};
  CyberGloveCounters counters_;
  bool poll_pending_ = false;  // poll mode: a 'G' is out, its record not yet in
  std::string gone_reason_;
};

}  // namespace teleop::gloves
