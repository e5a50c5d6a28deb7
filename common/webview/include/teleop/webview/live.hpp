#pragma once
// The pieces of the web view's data that are pure code (docs/webview.md): the arm model as
// the page's JSON (/model, for its own forward kinematics), each server's status over the
// last seconds (a bounded timeline), and the fixed edges of the latency histograms the
// snapshot and the monitor's report carry. No DDS, no clocks, no files.

#include <cstddef>
#include <cstdint>
#include <deque>
#include <string>
#include <string_view>
#include <vector>

#include "teleop/kinematics/arm_model.hpp"

namespace teleop::webview {

/// The arm model as one JSON object: {"name", "convention": "modified"|"standard", "dof",
/// "joints": [{"a_m", "alpha_rad", "d_m", "theta_offset_rad", "q_min_rad", "q_max_rad"}],
/// "flange": 16 numbers (the 4 x 4 transform, row by row), "source"}. Every number finite
/// (the arm's configuration refuses others); at most 16 joints, as the arm's state carries.
std::string arm_model_json(const kinematics::ArmModel& model, const std::string& source);

/// The latency histograms' bin edges, ms: 0.01 ms to 10 s, five bins a decade (31 edges,
/// so 32 counts: below 0.01 ms, the 30 bins, 10 s and beyond).
const std::vector<double>& latency_bin_edges_ms();

/// One server's status over the last `window_s` seconds, as segments of one status each,
/// from the stamps of its states. Bounded: at most `max_segments` (the oldest dropped first,
/// so a status that flaps faster than that shows only its latest changes). A segment ends
/// at the last state of its status; a silence longer than `gap_s` (no state: the server
/// stopped or the wire did) ends it too, so the timeline shows the gap. Not thread-safe.
class StatusTimeline {
 public:
  struct Segment {
    std::string status;
    std::int64_t from_ns = 0, to_ns = 0;  // the stamps of its first and last state
  };

  explicit StatusTimeline(double window_s = 60.0, std::size_t max_segments = 240,
                          double gap_s = 1.0);

  /// A state of `status` stamped `stamp_ns`. Older than the latest one: ignored.
  void add(std::string_view status, std::int64_t stamp_ns);
  /// The segments that reach into [now - window, now], oldest first.
  std::vector<Segment> segments(std::int64_t now_ns) const;
  /// The same as a JSON array: [{"status", "from_s", "to_s"}], seconds relative to now
  /// (negative: before it; from_s clipped to -window_s).
  std::string json(std::int64_t now_ns) const;
  std::size_t size() const { return segments_.size(); }
  double window_s() const { return window_s_; }
  std::size_t max_segments() const { return max_segments_; }

 private:
  double window_s_;
  std::size_t max_segments_;
  std::int64_t window_ns_, gap_ns_;
  std::deque<Segment> segments_;
};

}  // namespace teleop::webview
