#pragma once
// The dead-man switch's device (docs/deadman.md): an input device (/dev/input/eventN) read
// without ever blocking, its key's state kept by KeyState. The device going away (a read error
// such as ENODEV, end of file, its path removed or replaced) is a release; it is then opened
// again every retry period until it is back. Each change of connection is logged once.
//
// Single-threaded: the tracker calls poll() and take() from its publishing loop, once per
// sample; a poll reads what is there and returns.

#include <sys/types.h>

#include <array>
#include <cstdint>
#include <string>

#include "teleop/deadman/key_state.hpp"

namespace teleop::deadman {

class EvdevSwitch {
 public:
  /// Opens nothing yet: the first poll() does. `retry_ns`: how often a missing device is tried
  /// again (and a present one's path checked).
  explicit EvdevSwitch(Spec spec, std::int64_t retry_ns = 500'000'000);
  ~EvdevSwitch();
  EvdevSwitch(const EvdevSwitch&) = delete;
  EvdevSwitch& operator=(const EvdevSwitch&) = delete;

  /// Reads every event the device has (non-blocking), notices it gone, reopens it when due.
  /// `now_ns`: CLOCK_MONOTONIC.
  void poll(std::int64_t now_ns);
  /// The state for the next published sample (KeyState::take(): a release since the last
  /// one is never skipped). Released whenever the device is not connected.
  bool take() { return key_.take(); }
  bool held() const { return key_.held(); }
  /// The device is open and has not ended.
  bool connected() const { return connected_; }

  const Spec& spec() const { return spec_; }
  const Counters& counters() const { return key_.counters(); }
  /// How often the device was opened again after its first opening: each open that found it
  /// there (it stayed open, or gave records before it ended), not the retries that found it
  /// absent or at end of file at once (a FIFO without a writer).
  std::uint64_t reopenings() const { return reopenings_; }
  /// "N presses, N releases, ..." for the end-of-run log line.
  std::string summary() const;

 private:
  void try_open(std::int64_t now_ns);
  /// Reads until the device has nothing more; false when it ended or failed (and is closed).
  bool read_available();
  /// The device's current key state (EVIOCGKEY); released where the ioctl does not apply.
  void read_key_state();
  void close_device();
  /// Closes the device and releases the key; logs `why` when the device was connected, or
  /// when it stays away for a new reason (ENOENT, then EACCES once udev made the node).
  void lose(const std::string& why);

  Spec spec_;
  std::int64_t retry_ns_;
  KeyState key_;
  RecordDecoder decoder_;
  int fd_ = -1;
  bool connected_ = false;
  bool ever_connected_ = false;
  std::string last_problem_;  // why the device is not connected (empty: it is, or was never tried)
  std::int64_t next_check_ns_ = 0;  // next reopen (closed) or path check (open)
  dev_t dev_ = 0;
  ino_t ino_ = 0;
  std::uint64_t reopenings_ = 0;
  std::uint64_t read_bytes_ = 0;  // bytes the last read_available() call read
};

}  // namespace teleop::deadman
