#pragma once
// Test support: waiting for what a teleop-record process has put on the disk. The tests give
// the recorder a flush interval of 0.1 s (its default is 1 s) and wait until the session holds
// the publisher's last sample (seq N - 1 of its "published N samples"), instead of a fixed time
// for "the last samples reach the recorder". (A loaded machine may cost a recorder the first
// few: what a test needs is the end of the stream.)

#include <cstddef>
#include <cstdint>
#include <exception>
#include <fstream>
#include <string>

#include "process.hpp"
#include "teleop/session/session.hpp"

namespace teleop::testing {

/// A teleop-record --config file that flushes every 0.1 s.
inline std::string fast_flush_config() {
  const std::string path = temp_path("record_flush_0.1s.yaml");
  std::ofstream(path) << "flush_interval_s: 0.1\n";
  return path;
}

/// Glove samples in a recording (a session folder or an MCAP file); 0 while it cannot be read.
inline std::size_t recorded_gloves(const std::string& path) {
  try {
    return session::read_glove(path).size();
  } catch (const std::exception&) {
    return 0;
  }
}
/// Whether a recording's last glove (or wrist) sample is seq `seq`: the stream's end is in.
inline bool recorded_glove_up_to(const std::string& path, std::uint64_t seq) {
  try {
    const auto r = session::read_glove(path);
    return !r.empty() && r.back().header.seq >= seq;
  } catch (const std::exception&) {
    return false;
  }
}
inline bool recorded_wrist_up_to(const std::string& path, std::uint64_t seq) {
  try {
    const auto r = session::read_wrist(path);
    return !r.empty() && r.back().header.seq >= seq;
  } catch (const std::exception&) {
    return false;
  }
}
/// Wrist samples in a recording; 0 while it cannot be read.
inline std::size_t recorded_wrists(const std::string& path) {
  try {
    return session::read_wrist(path).size();
  } catch (const std::exception&) {
    return 0;
  }
}

}  // namespace teleop::testing
