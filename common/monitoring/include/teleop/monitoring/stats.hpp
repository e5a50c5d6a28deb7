#pragma once
// teleop-monitor's statistics (docs/webview.md, "The monitor's report"): what each topic
// delivered and how late, what the mapping recognised against what a synthetic operator
// performed, how closely the arm follows its target, whom each server obeys, and the latency
// from a headset's XR frames. Pure: time is an argument (CLOCK_REALTIME ns, as the samples'
// stamps), no DDS entity, no file.
//
// Memory is bounded however long the monitor runs: latencies go into fixed-bin histograms
// (count, min, max and mean exact, percentiles within 1 %: teleop/core/histogram.hpp), the
// applied commands already counted into a fixed window per server (teleop/core/seq_window.hpp).
// Every class is thread-safe (one mutex each): the monitor's readers call them from Fast
// DDS's listener threads.

#include <nlohmann/json.hpp>

#include <array>
#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <teleop/idl/teleopPubSubTypes.h>

#include "teleop/core/histogram.hpp"
#include "teleop/core/seq_window.hpp"
#include "teleop/evaluation/confusion.hpp"

namespace teleop::monitoring {

/// A histogram's summary as the report's JSON: count, min, max, mean exact; the percentiles
/// (p50, p90, p99, p999) from fixed bins, within relative_error (teleop/core/histogram.hpp).
nlohmann::json histogram_json(const Histogram& h);

/// Latencies in ms: resolved from 1 us to 1000 s, percentiles within 1 %.
constexpr Histogram::Options kLatencyMs{.lowest = 1e-3, .highest = 1e6, .relative_error = 0.01};

/// What one topic delivered, over the whole run and since the last take_interval(), per
/// publisher (Header.source):
///   lost          the seqs skipped between one sample and the next higher one (a gap of k
///                 numbers counts k);
///   out_of_order  samples whose seq is not above the publisher's highest so far (a
///                 duplicate, a late one, a publisher that started again from 0, and the
///                 wrap of the 64-bit seq): never counted as lost;
///   latency_ms    receipt - origin_stamp_ns of the samples that carry an origin (not 0); of
///                 a state topic only the first state that carries an applied command
///                 (`applied`: later states repeat the same origin and would only add the
///                 time since).
/// Memory: a fixed-bin histogram per series and, per publisher, its highest seq and (state
/// topics) a SeqWindow of the applied commands.
class TopicStats {
 public:
  explicit TopicStats(std::string name) : name_(std::move(name)) {}

  /// Records a sample's header received at `now_ns` (CLOCK_REALTIME); `applied` is the
  /// applied command's seq for state topics, or nullopt to count every sample's latency.
  void record(const Header& h, std::optional<std::uint64_t> applied, std::int64_t now_ns);
  /// Counts one state of `status` (the report's "status" object).
  void count_status(const std::string& status);

  /// {"topic", "samples", "lost", "rate_hz" (samples / duration_s), "latency_ms" (the
  /// histogram's summary), "latency_histogram" ({"edges_ms", "counts"} on the web view's
  /// bins), "out_of_order", "publishers", "status" (when any was counted)}.
  nlohmann::json report(double duration_s) const;
  /// The web view's numbers (docs/webview.md): {"topic", "samples", "lost", "publishers",
  /// "latency_count", "latency_bins", "latency_p50_ms", "latency_p99_ms" (null before any)}.
  nlohmann::json live() const;
  /// The counts and latencies since the last call (or the start), as report() without the
  /// histogram, publishers and status; starts a new interval.
  nlohmann::json take_interval(double duration_s);
  /// The bytes this object holds: bounded by the number of publishers, not of samples.
  std::size_t memory_bytes() const;

 private:
  struct Counts {
    std::uint64_t samples = 0, lost = 0;
    Histogram latency_ms{kLatencyMs};
  };
  struct Publisher {
    std::uint64_t last_seq = 0;
    SeqWindow applied;  // state topics: the applied commands already counted
  };
  nlohmann::json counts_json(const Counts& c, double duration_s) const;

  std::string name_;
  mutable std::mutex mutex_;
  Counts total_, interval_;
  std::uint64_t out_of_order_ = 0;
  std::map<std::string, Publisher> publishers_;
  std::map<std::string, std::uint64_t> statuses_;
};

/// The name of a HandCommand.grasp_type, as the mapping libraries name it: paper 1's grasp
/// types (GT 0 none, 1..9) or, for paper 2's gesture mapping, its gestures (0 none, 1..3);
/// "unknown" for any other number.
std::string class_name(bool gesture, int gt);

/// What the mapping recognised against what a synthetic operator performed: the glove sample
/// says what it performs (GloveSample.performed, -1 when unknown) and the command derived
/// from it says what was recognised (HandCommand.grasp_type); they are joined on the
/// command's origin_stamp_ns = the glove sample's stamp_ns. Classes outside 0..9 are not
/// counted.
class RecognitionStats {
 public:
  using Confusion = evaluation::BasicConfusionMatrix<0, 9>;  // [performed][recognised]

  void on_glove(std::int64_t stamp_ns, int performed);
  /// A hand command: its origin, grasp_type, mode and (paper 2's gesture mapping) progress.
  void on_command(std::int64_t origin_ns, int gt, MappingMode mode, double progress);
  /// Hand commands counted by mode name (session::mapping_mode_name).
  std::map<std::string, std::uint64_t> modes();
  /// Joins what can be joined; entries older than `now_ns - keep_ns` that found no partner
  /// are dropped, so that long runs use bounded memory.
  void compact(std::int64_t now_ns, std::int64_t keep_ns);
  /// Joins everything, then {"modes", "confusion" (10 x 10, [performed][recognised], when
  /// any pair joined), "progress" ({"count", "mean", "max", "closed_share" (p >= 0.99)},
  /// when a gesture command carried one)}.
  nlohmann::json report();
  /// The joined pairs so far.
  Confusion confusion() const;

 private:
  mutable std::mutex mutex_;
  std::map<std::int64_t, int> performed_;   // glove stamp -> performed
  std::map<std::int64_t, int> recognised_;  // command origin -> recognised
  Confusion confusion_;
  std::map<std::string, std::uint64_t> modes_;
  std::uint64_t progress_count_ = 0, progress_closed_ = 0;  // gesture commands; p >= 0.99
  double progress_sum_ = 0.0, progress_max_ = 0.0;
};

/// The distance between two poses' positions, in the poses' unit (m).
double position_error(const Pose& a, const Pose& b);
/// The angle of the rotation from one pose's orientation to the other's, rad in [0, pi]:
/// 2 acos(|qa . qb|), the dot product clamped to 1 (q and -q are one rotation). The
/// quaternions are taken as unit ones (the arm server's are).
double orientation_error_rad(const Pose& a, const Pose& b);

/// How closely the arm follows its target (ArmState: target vs ee_pose, in TRACKING states
/// only) and the arm server's limit and singularity events (cumulative counters in every
/// state; the last seen per server is summed over the servers).
class ArmTrackingStats {
 public:
  void on_state(const ArmState& s);
  /// {"tracking_error_mm", "tracking_error_deg" (histogram summaries), "min_manipulability"
  /// (when any TRACKING state came), "events" ({"refused_commands", "joint_limit",
  /// "velocity_limit", "singularity"})}.
  nlohmann::json report() const;

 private:
  struct Events {
    std::uint64_t refused = 0, joint_limit = 0, velocity_limit = 0, singularity = 0;
  };
  mutable std::mutex mutex_;
  Histogram position_mm_{{.lowest = 1e-3, .highest = 1e6, .relative_error = 0.01}};
  Histogram orientation_deg_{{.lowest = 1e-5, .highest = 360, .relative_error = 0.01}};
  double min_manipulability_ = std::numeric_limits<double>::infinity();
  std::map<std::string, Events> events_;  // per arm server
};

/// Whom each server obeys (HandState / ArmState command_source, command_writers; docs/qos.md):
/// the sources seen in order (at most 16 listed; a flapping source is counted, not listed),
/// how often the source changed, the most command writers matched.
class CommandSourceStats {
 public:
  void on_state(const std::string& source, std::uint32_t writers);
  /// {"sources": [{"source", "states"}], "changes", "max_command_writers"}.
  nlohmann::json report() const;

 private:
  static constexpr std::size_t kMaxSources = 16;
  mutable std::mutex mutex_;
  std::vector<std::pair<std::string, std::uint64_t>> sources_;
  std::uint64_t changes_ = 0;
  std::uint32_t max_writers_ = 0;
};

/// The latency from a headset's XR frames (docs/xr.md, "Latency"): teleop-xr publishes
/// teleop/glove and teleop/wrist under one source name, each sample's origin_stamp_ns the
/// frame's XRFrame time mapped to its wall clock. A glove publisher that also publishes
/// teleop/wrist under its name is taken as a headset (teleop-glove and teleop-tracker are
/// two components, two names); the frame-to-glove latency is each of its glove samples'
/// stamp_ns - origin_stamp_ns (both on teleop-xr's clock, so no clock between machines
/// enters it).
class HeadsetLatency {
 public:
  void on_glove(const Header& h);
  void on_wrist(const Header& h);
  /// True once a glove publisher also published a wrist sample.
  bool headset() const;
  /// {"source", "frame_to_glove_ms" (histogram summary)} of the headset (the first one
  /// seen), or null when no glove publisher is a headset.
  nlohmann::json report() const;

 private:
  static constexpr std::size_t kMaxSources = 16;
  mutable std::mutex mutex_;
  std::map<std::string, Histogram> glove_ms_;  // per glove source (at most kMaxSources)
  std::vector<std::string> wrist_sources_;     // at most kMaxSources
};

}  // namespace teleop::monitoring
