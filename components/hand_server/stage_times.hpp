#pragma once
// teleop-hand-server's --stats: latency per stage inside the server, for deploy/bench.sh.

#include <array>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "teleop/core/log.hpp"

namespace teleop::hand_server {

/// --stats FILE: latency per stage inside the server, in ns, for deploy/bench.sh. The stages
/// no topic shows: mapper -> server (one DDS hop, CLOCK_REALTIME stamps), operator -> server,
/// command received -> its CAN frames written, frames written -> the hand's state vector
/// back (the hand's turnaround), state frame received -> teleop/hand/state written
/// (CLOCK_MONOTONIC). Not thread-safe: used under the server's mutex.
class StageTimes {
 public:
  enum Stage {
    kCommandHop,
    kOperatorToServer,
    kCommandToFrames,
    kHandTurnaround,
    kFrameToState,
    kCount
  };
  static constexpr std::size_t kMaxSamples = 1'000'000;  // per stage: 16 min at 1 kHz
  explicit StageTimes(std::string path) : path_(std::move(path)) {}
  bool enabled() const { return !path_.empty(); }
  void add(Stage stage, std::int64_t ns) {
    if (enabled() && series_[stage].size() < kMaxSamples) series_[stage].push_back(ns);
  }
  /// Writes the JSON object (through a temporary file and a rename) with `extra` members.
  void write(const std::string& extra) const {
    if (!enabled()) return;
    static constexpr const char* kNames[kCount] = {"command_hop", "operator_to_server",
                                                   "command_to_frames", "hand_turnaround",
                                                   "frame_to_state"};
    const std::string tmp = path_ + ".tmp";
    {
      std::ofstream f(tmp, std::ios::trunc);
      f << "{\"component\": \"hand-server\", \"unit\": \"ns\", " << extra << "\"stages\": {";
      for (int k = 0; k < kCount; ++k) {
        f << (k ? ", " : "") << '"' << kNames[k] << "\": [";
        for (std::size_t i = 0; i < series_[k].size(); ++i) f << (i ? "," : "") << series_[k][i];
        f << ']';
      }
      f << "}}\n";
      if (!f.flush()) {
        log::error("cannot write the stage statistics to ", tmp);
        return;
      }
    }
    if (std::rename(tmp.c_str(), path_.c_str()) != 0) {
      log::error("cannot rename ", tmp, " to ", path_);
      return;
    }
    log::info("stage statistics: ", path_);
  }

 private:
  std::string path_;
  std::array<std::vector<std::int64_t>, kCount> series_;
};

}  // namespace teleop::hand_server
