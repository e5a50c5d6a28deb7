#pragma once
// teleop-hand-server's --stats: latency per stage inside the server, for deploy/bench.sh.

#include <array>
#include <cstdint>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "teleop/core/error.hpp"
#include "teleop/core/file.hpp"
#include "teleop/core/histogram.hpp"
#include "teleop/core/log.hpp"

namespace teleop::hand_server {

/// --stats FILE: latency per stage inside the server, in ns, for deploy/bench.sh. The stages
/// no topic shows: mapper -> server (one DDS hop, CLOCK_REALTIME stamps), operator -> server,
/// command received -> its CAN frames written, frames written -> the hand's state vector
/// back (the hand's turnaround), state frame received -> teleop/hand/state written
/// (CLOCK_MONOTONIC).
///
/// Bounded memory however long the server runs: per stage an exact count, min, max and mean
/// with percentiles from a fixed-bin histogram (teleop/core/histogram.hpp, within 1 %), and
/// the values themselves as a uniform random sample of at most kReservoir of them (reservoir
/// sampling, algorithm R, fixed seed), which is every value of a run shorter than that (about
/// 100 s at 1 kHz). The file says which. Not thread-safe: used under the server's mutex.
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
  static constexpr std::size_t kReservoir = 100'000;  // values kept per stage, at most

  explicit StageTimes(std::string path) : path_(std::move(path)) {
    Histogram::Options o;
    o.lowest = 100.0;   // ns: 0.1 us
    o.highest = 1e12;   // ns: 1000 s
    for (auto& h : histograms_) h = Histogram(o);
  }
  bool enabled() const { return !path_.empty(); }
  void add(Stage stage, std::int64_t ns) {
    if (!enabled()) return;
    histograms_[stage].add(static_cast<double>(ns));
    std::vector<std::int64_t>& kept = kept_[stage];
    const std::uint64_t seen = ++seen_[stage];
    if (kept.size() < kReservoir) {
      kept.push_back(ns);
    } else {
      const std::uint64_t i = std::uniform_int_distribution<std::uint64_t>(0, seen - 1)(rng_);
      if (i < kReservoir) kept[static_cast<std::size_t>(i)] = ns;
    }
  }
  /// Writes the JSON object (write_file_atomic) with `extra` members; logs a failure.
  void write(const std::string& extra) const {
    if (!enabled()) return;
    static constexpr const char* kNames[kCount] = {"command_hop", "operator_to_server",
                                                   "command_to_frames", "hand_turnaround",
                                                   "frame_to_state"};
    std::string f = "{\"component\": \"hand-server\", \"unit\": \"ns\", " + extra;
    f += "\"sampling\": \"stages: every value up to " + std::to_string(kReservoir) +
         " per stage, beyond that a uniform random sample of that many (reservoir); "
         "summaries: exact count, min, max, mean, percentiles from a fixed-bin histogram\", ";
    f += "\"summaries\": {";
    for (int k = 0; k < kCount; ++k) {
      f += std::string(k ? ", " : "") + '"' + kNames[k] + "\": " + histograms_[k].summary().to_json();
    }
    f += "}, \"stages\": {";
    for (int k = 0; k < kCount; ++k) {
      f += std::string(k ? ", " : "") + '"' + kNames[k] + "\": [";
      for (std::size_t i = 0; i < kept_[k].size(); ++i) {
        if (i) f += ',';
        f += std::to_string(kept_[k][i]);
      }
      f += ']';
    }
    f += "}}\n";
    try {
      write_file_atomic(path_, f);
      log::info("stage statistics: ", path_);
    } catch (const Error& e) {
      log::error("cannot write the stage statistics: ", e.what());
    }
  }

 private:
  std::string path_;
  std::array<Histogram, kCount> histograms_;
  std::array<std::vector<std::int64_t>, kCount> kept_;
  std::array<std::uint64_t, kCount> seen_{};
  std::mt19937_64 rng_{42};
};

}  // namespace teleop::hand_server
