// teleop-monitor: subscribes to every teleop/* topic and reports what flowed: samples per
// topic, samples lost (gaps in each publisher's seq), operator-to-robot latency measured from
// origin_stamp_ns, and the servers' status. The demo's summary is its report.
//
// Latency of a state topic counts each applied command once, at the first state that carries
// it: later states repeat the same origin and would only add the time since.
//
// Memory is bounded however long it runs: latencies go into fixed-bin histograms (count, min,
// max and mean exact, percentiles within 1 %: teleop/core/histogram.hpp), the applied
// commands already counted into a fixed window per server (teleop/core/seq_window.hpp).

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "teleop/app/app.hpp"
#include "teleop/config/arm_config.hpp"
#include "teleop/config/config_node.hpp"
#include "teleop/core/error.hpp"
#include "teleop/core/file.hpp"
#include "teleop/core/histogram.hpp"
#include "teleop/core/log.hpp"
#include "teleop/core/seq_window.hpp"
#include "teleop/core/shutdown.hpp"
#include "teleop/core/time.hpp"
#include "teleop/dds/participant.hpp"
#include "teleop/gesture/gesture.hpp"
#include "teleop/kinematics/models.hpp"
#include "teleop/mapping/fuzzy.hpp"
#include "teleop/session/session.hpp"
#include "teleop/webview/live.hpp"
#include "teleop/webview/web_server.hpp"

namespace teleop::monitor {
namespace {

/// A histogram's summary as the report's JSON: count, min, max, mean exact; the percentiles
/// (p50, p90, p99, p999) from fixed bins, within relative_error (teleop/core/histogram.hpp).
nlohmann::json histogram_json(const Histogram& h) {
  return nlohmann::json::parse(h.summary().to_json());
}

/// Latencies in ms: resolved from 1 us to 1000 s, percentiles within 1 %.
constexpr Histogram::Options kLatencyMs{.lowest = 1e-3, .highest = 1e6, .relative_error = 0.01};

/// What one topic delivered, over the whole run and since the last take_interval(). Memory
/// is bounded: a fixed-bin histogram per series and, per publisher, its last seq and (state
/// topics) a SeqWindow of the applied commands. Thread-safe: each reader's callback locks it.
class TopicStats {
 public:
  explicit TopicStats(std::string name) : name_(std::move(name)) {}

  /// Records a sample's header; `applied` is the applied command's seq for state topics
  /// (count latency once per applied command, at the first state that carries it) or nullopt
  /// to count every sample.
  void record(const Header& h, std::optional<std::uint64_t> applied) {
    const std::int64_t now = realtime_ns();
    const std::lock_guard lock(mutex_);
    ++total_.samples;
    ++interval_.samples;
    auto [it, first] = publishers_.try_emplace(h.source().to_string());
    Publisher& p = it->second;
    if (first) {
      p.last_seq = h.seq();
    } else {
      if (h.seq() > p.last_seq + 1) {
        total_.lost += h.seq() - p.last_seq - 1;
        interval_.lost += h.seq() - p.last_seq - 1;
      }
      if (h.seq() <= p.last_seq) ++out_of_order_;
      p.last_seq = std::max(p.last_seq, h.seq());
    }
    if (h.origin_stamp_ns() == 0) return;  // nothing applied yet
    if (applied && !p.applied.first_seen(*applied, h.origin_stamp_ns())) return;
    const double ms = static_cast<double>(now - h.origin_stamp_ns()) * 1e-6;
    total_.latency_ms.add(ms);
    interval_.latency_ms.add(ms);
  }

  void count_status(const std::string& status) {
    const std::lock_guard lock(mutex_);
    ++statuses_[status];
  }

  nlohmann::json report(double duration_s) const {
    const std::lock_guard lock(mutex_);
    nlohmann::json j = counts_json(total_, duration_s);
    // The whole run's latencies on the web view's coarse bins, for the demo's plot: 32
    // counts that add up to latency_ms.count (docs/webview.md).
    j["latency_histogram"] = {
        {"edges_ms", webview::latency_bin_edges_ms()},
        {"counts", total_.latency_ms.counts_in(webview::latency_bin_edges_ms())}};
    j["out_of_order"] = out_of_order_;
    j["publishers"] = publishers_.size();
    if (!statuses_.empty()) j["status"] = statuses_;
    return j;
  }

  /// The web view's numbers (docs/webview.md): samples and losses so far, the latency
  /// percentiles of the whole run. Cheap enough for 20 Hz: a copy of fixed bins' summary.
  nlohmann::json live() const {
    const std::lock_guard lock(mutex_);
    const auto l = total_.latency_ms.summary();
    nlohmann::json j;
    j["topic"] = name_;
    j["samples"] = total_.samples;
    j["lost"] = total_.lost;
    j["publishers"] = publishers_.size();
    j["latency_count"] = l.count;
    // 32 counts on latency_bin_edges_ms (the snapshot's), a copy of fixed bins: bounded.
    j["latency_bins"] = total_.latency_ms.counts_in(webview::latency_bin_edges_ms());
    if (l.count > 0) {
      j["latency_p50_ms"] = l.p50;
      j["latency_p99_ms"] = l.p99;
    } else {
      j["latency_p50_ms"] = nullptr;
      j["latency_p99_ms"] = nullptr;
    }
    return j;
  }

  /// The counts and latencies since the last call (or the start), and starts a new interval.
  nlohmann::json take_interval(double duration_s) {
    const std::lock_guard lock(mutex_);
    nlohmann::json j = counts_json(interval_, duration_s);
    interval_.samples = interval_.lost = 0;
    interval_.latency_ms.clear();
    return j;
  }

  /// The bytes this object holds: bounded by the number of publishers, not of samples.
  std::size_t memory_bytes() const {
    const std::lock_guard lock(mutex_);
    std::size_t n = sizeof(*this) + total_.latency_ms.memory_bytes() +
                    interval_.latency_ms.memory_bytes() - 2 * sizeof(Histogram);
    for (const auto& [source, p] : publishers_) n += sizeof(p) + source.capacity() + 64;
    return n;
  }

 private:
  struct Counts {
    std::uint64_t samples = 0, lost = 0;
    Histogram latency_ms{kLatencyMs};
  };
  struct Publisher {
    std::uint64_t last_seq = 0;
    SeqWindow applied;  // state topics: the applied commands already counted
  };

  nlohmann::json counts_json(const Counts& c, double duration_s) const {
    nlohmann::json j;
    j["topic"] = name_;
    j["samples"] = c.samples;
    j["lost"] = c.lost;
    j["rate_hz"] = duration_s > 0 ? static_cast<double>(c.samples) / duration_s : 0.0;
    j["latency_ms"] = histogram_json(c.latency_ms);
    return j;
  }

  std::string name_;
  mutable std::mutex mutex_;
  Counts total_, interval_;
  std::uint64_t out_of_order_ = 0;
  std::map<std::string, Publisher> publishers_;
  std::map<std::string, std::uint64_t> statuses_;
};

/// What the mapping recognised against what a synthetic operator performed: the glove sample
/// says what it performs (GloveSample.performed, -1 when unknown) and the command derived
/// from it says what was recognised (HandCommand.grasp_type); they are joined on the
/// command's origin_stamp_ns. Thread-safe.
class RecognitionStats {
 public:
  static constexpr int kClasses = 10;  // GT 0 (none) .. 9

  void on_glove(std::int64_t stamp, int performed) {
    const std::lock_guard lock(mutex_);
    if (performed >= 0 && performed < kClasses) performed_.emplace(stamp, performed);
  }
  void on_command(std::int64_t origin, int gt, MappingMode mode, double progress) {
    const std::lock_guard lock(mutex_);
    ++modes_[session::mapping_mode_name(mode)];
    if (mode == MODE_GESTURE && std::isfinite(progress)) {  // paper 2's grasp progress p
      ++progress_count_;
      progress_sum_ += progress;
      progress_max_ = std::max(progress_max_, progress);
      progress_closed_ += progress >= 0.99 ? 1 : 0;
    }
    if (gt >= 0 && gt < kClasses) recognised_.emplace(origin, gt);
  }
  std::map<std::string, std::uint64_t> modes() {
    const std::lock_guard lock(mutex_);
    return modes_;
  }
  /// Joins what can be joined; entries older than `keep_ns` that found no partner are
  /// dropped, so that long runs use bounded memory.
  void compact(std::int64_t now, std::int64_t keep_ns) {
    const std::lock_guard lock(mutex_);
    for (auto it = recognised_.begin(); it != recognised_.end();) {
      if (auto p = performed_.find(it->first); p != performed_.end()) {
        ++confusion_[static_cast<std::size_t>(p->second)][static_cast<std::size_t>(it->second)];
        performed_.erase(p);
        it = recognised_.erase(it);
      } else {
        it = it->first < now - keep_ns ? recognised_.erase(it) : std::next(it);
      }
    }
    std::erase_if(performed_, [&](const auto& e) { return e.first < now - keep_ns; });
  }
  nlohmann::json report() {
    compact(std::numeric_limits<std::int64_t>::max(), 0);
    const std::lock_guard lock(mutex_);
    nlohmann::json j;
    j["modes"] = modes_;
    std::uint64_t joined = 0;
    for (const auto& row : confusion_) {
      for (auto v : row) joined += v;
    }
    if (joined > 0) j["confusion"] = confusion_;  // [performed][recognised]
    if (progress_count_ > 0) {
      const auto n = static_cast<double>(progress_count_);
      j["progress"] = {{"count", progress_count_},
                       {"mean", progress_sum_ / n},
                       {"max", progress_max_},
                       {"closed_share", static_cast<double>(progress_closed_) / n}};
    }
    return j;
  }


 private:
  std::mutex mutex_;
  std::map<std::int64_t, int> performed_;   // glove stamp -> performed
  std::map<std::int64_t, int> recognised_;  // command origin -> recognised
  std::array<std::array<std::uint64_t, kClasses>, kClasses> confusion_{};
  std::map<std::string, std::uint64_t> modes_;
  std::uint64_t progress_count_ = 0, progress_closed_ = 0;  // gesture commands; p >= 0.99
  double progress_sum_ = 0.0, progress_max_ = 0.0;
};

/// How closely the arm follows its target (ArmState: target vs ee_pose, in TRACKING states
/// only) and the arm server's limit and singularity events (cumulative counters in every
/// state; the last seen per server is reported). Thread-safe.
class ArmTrackingStats {
 public:
  void on_state(const ArmState& s) {
    const std::lock_guard lock(mutex_);
    Events& e = events_[s.header().source().to_string()];
    e = {s.refused_commands(), s.joint_limit_events(), s.velocity_limit_events(),
         s.singularity_events()};
    if (s.status() != ARM_TRACKING) return;
    const auto& a = s.target();
    const auto& b = s.ee_pose();
    const double dx = a.position().x() - b.position().x();
    const double dy = a.position().y() - b.position().y();
    const double dz = a.position().z() - b.position().z();
    position_mm_.add(1e3 * std::sqrt(dx * dx + dy * dy + dz * dz));
    const double dot = a.orientation().w() * b.orientation().w() +
                       a.orientation().x() * b.orientation().x() +
                       a.orientation().y() * b.orientation().y() +
                       a.orientation().z() * b.orientation().z();
    orientation_deg_.add(2.0 * std::acos(std::min(1.0, std::abs(dot))) * 180.0 / kPi);
    min_manipulability_ = std::min(min_manipulability_, s.manipulability());
  }

  nlohmann::json report() const {
    const std::lock_guard lock(mutex_);
    nlohmann::json j;
    j["tracking_error_mm"] = histogram_json(position_mm_);
    j["tracking_error_deg"] = histogram_json(orientation_deg_);
    if (!position_mm_.empty()) j["min_manipulability"] = min_manipulability_;
    Events total;
    for (const auto& [source, e] : events_) {
      total.refused += e.refused;
      total.joint_limit += e.joint_limit;
      total.velocity_limit += e.velocity_limit;
      total.singularity += e.singularity;
    }
    j["events"] = {{"refused_commands", total.refused},
                   {"joint_limit", total.joint_limit},
                   {"velocity_limit", total.velocity_limit},
                   {"singularity", total.singularity}};
    return j;
  }

 private:
  static constexpr double kPi = 3.14159265358979323846;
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
/// the sources seen in order, how often the source changed, the most command writers matched.
class CommandSourceStats {
 public:
  void on_state(const std::string& source, std::uint32_t writers) {
    const std::lock_guard lock(mutex_);
    max_writers_ = std::max(max_writers_, writers);
    if (source.empty()) return;  // no command applied yet
    if (sources_.empty() || sources_.back().first != source) {
      if (!sources_.empty()) ++changes_;
      if (sources_.size() < kMaxSources) sources_.emplace_back(source, 0);
    }
    if (sources_.back().first == source) ++sources_.back().second;
  }
  nlohmann::json report() const {
    const std::lock_guard lock(mutex_);
    nlohmann::json j;
    j["sources"] = nlohmann::json::array();
    for (const auto& [name, states] : sources_) {
      j["sources"].push_back({{"source", name}, {"states", states}});
    }
    j["changes"] = changes_;
    j["max_command_writers"] = max_writers_;
    return j;
  }

 private:
  static constexpr std::size_t kMaxSources = 16;  // a flapping source is counted, not listed
  mutable std::mutex mutex_;
  std::vector<std::pair<std::string, std::uint64_t>> sources_;
  std::uint64_t changes_ = 0;
  std::uint32_t max_writers_ = 0;
};

/// The name of a HandCommand.grasp_type, as the mapping libraries name it: paper 1's grasp
/// types (GT 0 none, 1..9) or, for paper 2's gesture mapping, its gestures (0 none, 1..3).
std::string class_name(bool gesture, int gt) {
  if (gt == 0) return "none";
  if (gesture) {
    return gt >= 1 && gt <= 3 ? std::string(gesture::gesture_name(static_cast<gesture::Gesture>(gt)))
                              : "unknown";
  }
  return gt >= 1 && gt <= 9 ? std::string(mapping::grasp_name(static_cast<mapping::GraspType>(gt)))
                            : "unknown";
}

/// The latest of each robot-side message for the web view (docs/webview.md): the last hand
/// command and state, the arm state, and when each server's status last changed. A fixed
/// size (a few joint vectors), replaced in place on the readers' threads. Thread-safe.
class LiveState {
 public:
  void on_hand_command(const HandCommand& c) {
    const std::lock_guard lock(mutex_);
    command_.seen = true;
    command_.stamp_ns = c.header().stamp_ns();
    command_.source = c.header().source().to_string();
    command_.mode = c.mode();
    command_.grasp_type = c.grasp_type();
    command_.progress = c.progress();
    command_.alpha = c.alpha();
    command_.joints.assign(c.joints().begin(), c.joints().end());
  }
  void on_hand_state(const HandState& s) {
    const std::lock_guard lock(mutex_);
    hand_.update(session::hand_status_name(s.status()), s.header().stamp_ns(),
                 s.header().source().to_string());
    hand_joints_.assign(s.joints().begin(), s.joints().end());
  }
  void on_arm_state(const ArmState& s) {
    const std::lock_guard lock(mutex_);
    arm_.update(session::arm_status_name(s.status()), s.header().stamp_ns(),
                s.header().source().to_string());
    arm_joints_.assign(s.joints().begin(), s.joints().end());
    arm_stamp_ns_ = s.header().stamp_ns();
    arm_ee_ = pose_of(s.ee_pose());
    arm_target_ = pose_of(s.target());
  }

  /// One row of --trace: `t_s`, then the hand's commanded and measured joints (`joints`
  /// columns each, empty where the message has fewer), then the arm's target and flange
  /// positions (m). Nothing before a hand command and a hand state came.
  std::optional<std::string> trace_row(double t_s, std::size_t joints) const {
    const std::lock_guard lock(mutex_);
    if (!command_.seen || hand_joints_.empty()) return std::nullopt;
    std::ostringstream row;
    row.precision(9);
    row << t_s;
    for (const auto* v : {&command_.joints, &hand_joints_}) {
      for (std::size_t i = 0; i < joints; ++i) {
        row << ',';
        if (i < v->size()) row << (*v)[i];
      }
    }
    for (const auto* p : {&arm_target_, &arm_ee_}) {
      for (std::size_t i = 0; i < 3; ++i) {
        row << ',';
        if (arm_stamp_ns_ != 0) row << (*p)[i];
      }
    }
    return row.str();
  }
  /// The joints of the latest hand command (0 before any): --trace's column count.
  std::size_t commanded_joints() const {
    const std::lock_guard lock(mutex_);
    return command_.joints.size();
  }

  /// {"hand": {...}, "arm": {...}, "servers": {...}} as the snapshot's parts.
  void add_to(nlohmann::json& j, std::int64_t now) const {
    const std::lock_guard lock(mutex_);
    nlohmann::json hand;
    hand["command_seen"] = command_.seen;
    hand["commanded"] = command_.joints;
    hand["measured"] = hand_joints_;
    if (command_.seen) {
      const bool gesture = command_.mode == MODE_GESTURE;
      hand["mode"] = session::mapping_mode_name(command_.mode);
      hand["command_source"] = command_.source;
      hand["command_age_s"] = static_cast<double>(now - command_.stamp_ns) * 1e-9;
      hand["grasp_type"] = command_.grasp_type;
      hand["grasp_name"] = class_name(gesture, command_.grasp_type);
      hand["progress"] = std::isfinite(command_.progress) ? nlohmann::json(command_.progress)
                                                         : nlohmann::json(nullptr);
      // Paper 1's nine memberships (TIe..disk); all 0 when the mapping computes none.
      const bool any = std::any_of(command_.alpha.begin(), command_.alpha.end(),
                                   [](double a) { return a != 0.0; });
      hand["memberships"] = any ? nlohmann::json(command_.alpha) : nlohmann::json(nullptr);
    }
    j["hand"] = hand;
    nlohmann::json arm;
    arm["joints"] = arm_joints_;
    if (arm_stamp_ns_ != 0) {
      // The arm server's own flange pose (its forward kinematics) and the target it follows:
      // the page draws the target and checks its kinematics against ee_pose.
      arm["stamp_ns"] = arm_stamp_ns_;
      arm["ee_pose"] = pose_json(arm_ee_);
      arm["target"] = pose_json(arm_target_);
    }
    j["arm"] = arm;
    j["servers"] = {{"hand", hand_.json(now)}, {"arm", arm_.json(now)}};
    j["timeline_window_s"] = hand_.timeline.window_s();
  }

 private:
  using Pose7 = std::array<double, 7>;  // x y z (m), w x y z
  static Pose7 pose_of(const Pose& p) {
    return {p.position().x(),    p.position().y(),    p.position().z(),   p.orientation().w(),
            p.orientation().x(), p.orientation().y(), p.orientation().z()};
  }
  static nlohmann::json pose_json(const Pose7& p) {
    return {{"position", {p[0], p[1], p[2]}}, {"orientation", {p[3], p[4], p[5], p[6]}}};
  }
  struct Server {
    std::string status, source;
    std::int64_t since_ns = 0, last_ns = 0;
    std::uint64_t changes = 0;
    webview::StatusTimeline timeline{60.0, 240};  // the last 60 s, at most 240 segments
    void update(const char* s, std::int64_t stamp, std::string from) {
      timeline.add(s, stamp);
      if (status != s) {
        if (!status.empty()) ++changes;
        status = s;
        since_ns = stamp;
      }
      last_ns = stamp;
      source = std::move(from);
    }
    nlohmann::json json(std::int64_t now) const {
      if (status.empty()) return {{"status", nullptr}};
      return {{"status", status},
              {"source", source},
              {"since_ns", since_ns},
              {"since_s", static_cast<double>(now - since_ns) * 1e-9},
              {"last_state_age_s", static_cast<double>(now - last_ns) * 1e-9},
              {"changes", changes},
              {"timeline", nlohmann::json::parse(timeline.json(now))}};
    }
  };
  struct Command {
    bool seen = false;
    std::int64_t stamp_ns = 0;
    std::string source;
    MappingMode mode = MODE_JOINT;
    int grasp_type = 0;
    double progress = 0.0;
    std::array<double, 9> alpha{};
    std::vector<double> joints;
  };
  mutable std::mutex mutex_;
  Command command_;
  std::vector<double> hand_joints_, arm_joints_;
  std::int64_t arm_stamp_ns_ = 0;  // 0: no arm state yet
  Pose7 arm_ee_{}, arm_target_{};
  Server hand_, arm_;
};

void print_command_sources(const nlohmann::json& r) {
  if (!r.contains("command_sources")) return;
  for (const auto& [server, c] : r["command_sources"].items()) {
    std::printf("%s command source:", server.c_str());
    if (c["sources"].empty()) std::printf(" none applied");
    for (const auto& s : c["sources"]) {
      std::printf(" %s (%llu states)", s["source"].get<std::string>().c_str(),
                  s["states"].get<unsigned long long>());
    }
    const auto writers = c["max_command_writers"].get<unsigned>();
    std::printf("; %llu changes; other command writers: %s\n",
                c["changes"].get<unsigned long long>(),
                writers > 1 ? (std::to_string(writers - 1) + " seen and ignored").c_str() : "none");
  }
}

/// The monitor observes the wire as it is: it never applies a profile's injected delay.
constexpr dds::ReaderOptions kWire{.apply_delay = false};

class MonitorComponent {
 public:
  explicit MonitorComponent(const dds::ParticipantOptions& options)
      : qos_source_(options.qos_file.empty() ? "built-in default.xml" : options.qos_file),
        domain_(options.domain),
        participant_(options),
        glove_(participant_, dds::kGlove,
               [this](const GloveSample& s, const dds::SampleMeta&) {
                 glove_stats_.record(s.header(), std::nullopt);
                 recognition_.on_glove(s.header().stamp_ns(), s.performed());
               },
               kWire),
        wrist_(participant_, dds::kWrist,
               [this](const WristPose& s, const dds::SampleMeta&) {
                 wrist_stats_.record(s.header(), std::nullopt);
               },
               kWire),
        hand_cmd_(participant_, dds::kHandCommand,
                  [this](const HandCommand& s, const dds::SampleMeta&) {
                    hand_cmd_stats_.record(s.header(), std::nullopt);
                    live_.on_hand_command(s);
                    recognition_.on_command(s.header().origin_stamp_ns(), s.grasp_type(), s.mode(),
                                            s.progress());
                  },
                  kWire),
        arm_cmd_(participant_, dds::kArmCommand,
                 [this](const ArmCommand& s, const dds::SampleMeta&) {
                   arm_cmd_stats_.record(s.header(), std::nullopt);
                 },
                 kWire),
        hand_state_(participant_, dds::kHandState,
                    [this](const HandState& s, const dds::SampleMeta&) {
                      hand_state_stats_.record(s.header(), s.applied_command_seq());
                      hand_state_stats_.count_status(session::hand_status_name(s.status()));
                      hand_source_.on_state(s.command_source().to_string(), s.command_writers());
                      live_.on_hand_state(s);
                    },
                    kWire),
        arm_state_(participant_, dds::kArmState,
                   [this](const ArmState& s, const dds::SampleMeta&) {
                     arm_state_stats_.record(s.header(), s.applied_command_seq());
                     arm_state_stats_.count_status(session::arm_status_name(s.status()));
                     arm_tracking_.on_state(s);
                     arm_source_.on_state(s.command_source().to_string(), s.command_writers());
                     live_.on_arm_state(s);
                   },
                   kWire) {}
  MonitorComponent(const MonitorComponent&) = delete;
  MonitorComponent& operator=(const MonitorComponent&) = delete;

  /// Runs for `duration_s` (0: until shutdown). With `interval_s` > 0, calls `on_interval`
  /// every interval with what each topic delivered in it (JSON, as the report's topics).
  nlohmann::json run(double duration_s, double interval_s = 0,
                     const std::function<void(const nlohmann::json&)>& on_interval = {}) {
    const std::int64_t start = monotonic_ns();
    // duration_ns clamps (--duration 1e300): start + it cannot overflow.
    const std::int64_t end =
        duration_s > 0 ? start + duration_ns(duration_s) : std::numeric_limits<std::int64_t>::max();
    const std::int64_t interval_ns = duration_ns(interval_s);
    std::int64_t interval_start = start;
    std::int64_t next_interval = interval_ns > 0 && on_interval
                                     ? start + interval_ns
                                     : std::numeric_limits<std::int64_t>::max();
    while (!wait_for_shutdown(std::min<std::int64_t>(
               {kNsPerS, end - monotonic_ns(), next_interval - monotonic_ns()})) &&
           monotonic_ns() < end) {
      recognition_.compact(realtime_ns(), 5 * kNsPerS);
      if (const std::int64_t now = monotonic_ns(); now >= next_interval) {
        const double span = static_cast<double>(now - interval_start) * 1e-9;
        nlohmann::json j;
        j["t_s"] = static_cast<double>(now - start) * 1e-9;
        j["duration_s"] = span;
        j["topics"] = nlohmann::json::array();
        for (TopicStats* t : topics()) j["topics"].push_back(t->take_interval(span));
        j["statistics_bytes"] = statistics_bytes();
        on_interval(j);
        interval_start = now;
        next_interval += interval_ns * (1 + (now - next_interval) / interval_ns);
      }
    }
    const double elapsed = static_cast<double>(monotonic_ns() - start) * 1e-9;
    nlohmann::json j;
    j["domain"] = domain_;
    j["qos"] = qos_source_;
    j["secured"] = participant_.secured();
    j["security"] = participant_.security();
    j["duration_s"] = elapsed;
    j["topics"] = nlohmann::json::array();
    for (const TopicStats* t : topics()) j["topics"].push_back(t->report(elapsed));
    j["recognition"] = recognition_.report();
    j["arm"] = arm_tracking_.report();
    // Bounded: the percentiles are estimates, the counts exact (teleop/core/histogram.hpp).
    j["latency_estimate"] = "fixed-bin histogram, percentiles within " +
                            std::to_string(static_cast<int>(kLatencyMs.relative_error * 100)) +
                            " % (count, min, max, mean exact)";
    j["statistics_bytes"] = statistics_bytes();
    j["command_sources"] = {{"hand server", hand_source_.report()},
                            {"arm server", arm_source_.report()}};
    return j;
  }

 /// The web view's snapshot (docs/webview.md) as one JSON line. Called on the web server's
  /// ticker thread only (rate_ is its own); each part under the lock of the statistics it
  /// reads, each held for a copy, never while anything is sent.
  std::string snapshot() {
    const std::int64_t now = realtime_ns();
    const std::int64_t mono = monotonic_ns();
    nlohmann::json j;
    j["time_ns"] = now;
    j["uptime_s"] = static_cast<double>(mono - started_) * 1e-9;
    j["domain"] = domain_;
    j["qos"] = qos_source_;
    j["secured"] = participant_.secured();
    j["security"] = participant_.security();
    j["latency_bin_edges_ms"] = webview::latency_bin_edges_ms();
    j["topics"] = nlohmann::json::array();
    const bool roll = mono - rate_.window_start >= kNsPerS;
    std::size_t i = 0;
    for (const TopicStats* t : topics()) {
      nlohmann::json tj = t->live();
      const auto samples = tj["samples"].get<std::uint64_t>();
      if (roll) {
        rate_.hz[i] = static_cast<double>(samples - rate_.samples[i]) /
                      (static_cast<double>(mono - rate_.window_start) * 1e-9);
        rate_.samples[i] = samples;
      }
      tj["rate_hz"] = rate_.hz[i];  // over the last whole second
      j["topics"].push_back(std::move(tj));
      ++i;
    }
    if (roll) rate_.window_start = mono;
    live_.add_to(j, now);
    j["recognition_modes"] = recognition_.modes();
    j["statistics_bytes"] = statistics_bytes();
    return j.dump();
  }

  /// --trace's header (its columns: LiveState::trace_row) once a hand command came, with
  /// its joint count; nullopt before.
  std::optional<std::pair<std::string, std::size_t>> trace_header() const {
    const std::size_t n = live_.commanded_joints();
    if (n == 0) return std::nullopt;
    std::string h = "t_s";
    for (const char* kind : {"commanded_", "measured_"}) {
      for (std::size_t i = 0; i < n; ++i) h += "," + std::string(kind) + std::to_string(i);
    }
    h += ",arm_target_x,arm_target_y,arm_target_z,arm_ee_x,arm_ee_y,arm_ee_z";
    return std::make_pair(h, n);
  }
  std::optional<std::string> trace_row(std::size_t joints) const {
    return live_.trace_row(static_cast<double>(monotonic_ns() - started_) * 1e-9, joints);
  }

 private:
  std::array<TopicStats*, 6> topics() {
    return {&glove_stats_,   &wrist_stats_,      &hand_cmd_stats_,
            &arm_cmd_stats_, &hand_state_stats_, &arm_state_stats_};
  }
  /// The bytes the per-topic statistics hold (the same after an hour as after a minute).
  std::size_t statistics_bytes() {
    std::size_t n = 0;
    for (const TopicStats* t : topics()) n += t->memory_bytes();
    return n;
  }

  std::string qos_source_;
  int domain_;
  TopicStats glove_stats_{dds::kGlove.name}, wrist_stats_{dds::kWrist.name},
      hand_cmd_stats_{dds::kHandCommand.name}, arm_cmd_stats_{dds::kArmCommand.name},
      hand_state_stats_{dds::kHandState.name}, arm_state_stats_{dds::kArmState.name};
  RecognitionStats recognition_;
  ArmTrackingStats arm_tracking_;
  LiveState live_;
  struct Rates {  // the snapshot's per-topic rates, on the web view's ticker thread only
    std::int64_t window_start = monotonic_ns();
    std::array<std::uint64_t, 6> samples{};
    std::array<double, 6> hz{};
  } rate_;
  std::int64_t started_ = monotonic_ns();
  CommandSourceStats hand_source_, arm_source_;  // on the state readers' threads
  dds::Participant participant_;
  dds::Reader<GloveSamplePubSubType> glove_;
  dds::Reader<WristPosePubSubType> wrist_;
  dds::Reader<HandCommandPubSubType> hand_cmd_;
  dds::Reader<ArmCommandPubSubType> arm_cmd_;
  dds::Reader<HandStatePubSubType> hand_state_;
  dds::Reader<ArmStatePubSubType> arm_state_;
};

/// --trace FILE: a row of MonitorComponent::trace_row() every 50 ms on its own thread, into
/// FILE.partial, renamed to FILE by finish(). Bounded: at most an hour of rows (72000), then
/// it stops writing and says so once.
class Trace {
 public:
  Trace(std::string path, const MonitorComponent& monitor)
      : path_(std::move(path)), partial_(path_ + ".partial"), monitor_(monitor) {
    out_.open(partial_, std::ios::trunc);
    if (!out_) throw ConfigError(partial_, "cannot open it for writing (--trace)");
    thread_ = std::thread([this] { loop(); });
  }
  ~Trace() { stop(); }
  Trace(const Trace&) = delete;
  Trace& operator=(const Trace&) = delete;

  /// Stops the thread, closes the file and puts it in place; @throws Error when it fails.
  void finish() {
    stop();
    out_.close();
    if (!out_) throw Error("--trace: writing " + partial_ + " failed");
    std::filesystem::rename(partial_, path_);
    log::info("trace: ", rows_, " rows in ", path_);
  }

 private:
  static constexpr std::uint64_t kMaxRows = 20 * 3600;
  void stop() {
    {
      const std::lock_guard lock(mutex_);
      stopping_ = true;
    }
    wake_.notify_all();
    if (thread_.joinable()) thread_.join();
  }
  void loop() {
    std::unique_lock lock(mutex_);
    auto next = std::chrono::steady_clock::now();
    std::size_t joints = 0;
    while (!stopping_) {
      next += std::chrono::milliseconds(50);
      if (wake_.wait_until(lock, next, [this] { return stopping_; })) break;
      if (joints == 0) {
        const auto header = monitor_.trace_header();
        if (!header) continue;
        joints = header->second;
        out_ << header->first << '\n';
      }
      if (rows_ >= kMaxRows) {
        if (rows_++ == kMaxRows) log::warn("trace: ", kMaxRows, " rows (an hour): no more written");
        continue;
      }
      if (const auto row = monitor_.trace_row(joints)) {
        out_ << *row << '\n';
        ++rows_;
      }
    }
    out_.flush();
  }

  std::string path_, partial_;
  const MonitorComponent& monitor_;
  std::ofstream out_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stopping_ = false;
  std::uint64_t rows_ = 0;
  std::thread thread_;
};

void print_summary(const nlohmann::json& r) {
  std::printf("\n=== teleop-dds summary: domain %d, %.1f s, QoS %s ===\n",
              r["domain"].get<int>(), r["duration_s"].get<double>(),
              r["qos"].get<std::string>().c_str());
  // Fast DDS 2.9 drops an unauthenticated peer silently: say what this run was.
  std::printf("secured: %s (%s)\n", r["secured"].get<bool>() ? "true" : "false",
              r["security"].get<std::string>().c_str());
  std::printf("%-22s %9s %6s %9s   %s\n", "topic", "samples", "lost", "rate Hz",
              "latency from operator sample: p50 / p99 / max ms");
  for (const auto& t : r["topics"]) {
    const auto& l = t["latency_ms"];
    std::printf("%-22s %9llu %6llu %9.1f   ", t["topic"].get<std::string>().c_str(),
                t["samples"].get<unsigned long long>(), t["lost"].get<unsigned long long>(),
                t["rate_hz"].get<double>());
    if (l["count"].get<std::size_t>() > 0 && t["topic"] != dds::kGlove.name &&
        t["topic"] != dds::kWrist.name) {
      std::printf("%.3f / %.3f / %.3f (n=%zu)", l["p50"].get<double>(), l["p99"].get<double>(),
                  l["max"].get<double>(), l["count"].get<std::size_t>());
    } else {
      std::printf("-");
    }
    std::printf("\n");
  }
  std::printf("latency percentiles: %s\n", r["latency_estimate"].get<std::string>().c_str());
  for (const auto& t : r["topics"]) {
    if (!t.contains("status")) continue;
    std::printf("%s status:", t["topic"].get<std::string>().c_str());
    for (const auto& [name, count] : t["status"].items()) {
      std::printf(" %s %llu", name.c_str(), count.get<unsigned long long>());
    }
    std::printf("\n");
  }
  const auto& arm = r["arm"];
  const auto& ep = arm["tracking_error_mm"];
  const auto& eo = arm["tracking_error_deg"];
  if (ep["count"].get<std::size_t>() > 0) {
    std::printf("arm tracking error (target vs ee_pose, TRACKING states, n=%zu): position "
                "%.2f / %.2f / %.2f mm, orientation %.3f / %.3f / %.3f deg (p50 / p99 / max); "
                "min manipulability %.4f\n",
                ep["count"].get<std::size_t>(), ep["p50"].get<double>(), ep["p99"].get<double>(),
                ep["max"].get<double>(), eo["p50"].get<double>(), eo["p99"].get<double>(),
                eo["max"].get<double>(), arm["min_manipulability"].get<double>());
  }
  const auto& ev = arm["events"];
  std::printf("arm events: %llu refused commands, %llu joint limit, %llu velocity limit, %llu "
              "singularity\n",
              ev["refused_commands"].get<unsigned long long>(),
              ev["joint_limit"].get<unsigned long long>(),
              ev["velocity_limit"].get<unsigned long long>(),
              ev["singularity"].get<unsigned long long>());
  const auto& rec = r["recognition"];
  std::uint64_t total = 0;
  for (const auto& [mode, count] : rec["modes"].items()) total += count.get<std::uint64_t>();
  if (total > 0) {
    std::printf("hand commands by mode:");
    for (const auto& [mode, count] : rec["modes"].items()) {
      std::printf(" %s %.1f %%", mode.c_str(),
                  100.0 * static_cast<double>(count.get<std::uint64_t>()) /
                      static_cast<double>(total));
    }
    std::printf("\n");
  }
  if (rec.contains("confusion")) {
    // Paper 2's gesture mapping: GT is the gesture id (1 power, 2 semi-power, 3 precision).
    const bool gestures = rec["modes"].contains("gesture");
    const std::size_t classes = gestures ? 4 : 10;
    const int width = gestures ? 10 : 7;
    const int label = gestures ? 10 : 8;
    if (gestures) {
      std::uint64_t all = 0;
      std::array<std::uint64_t, 4> recognised{};
      for (std::size_t p = 0; p < 10; ++p) {
        for (std::size_t g = 1; g < 4; ++g) {
          recognised[g] += rec["confusion"][p][g].get<std::uint64_t>();
          all += rec["confusion"][p][g].get<std::uint64_t>();
        }
      }
      std::printf("gestures recognised:");
      for (std::size_t g = 1; g < 4 && all > 0; ++g) {
        std::printf(" %s %.1f %%", class_name(true, static_cast<int>(g)).c_str(),
                    100.0 * static_cast<double>(recognised[g]) / static_cast<double>(all));
      }
      std::printf("\n");
    }
    if (rec.contains("progress")) {
      const auto& p = rec["progress"];
      std::printf(
          "gesture progress p (hand commands): mean %.2f, max %.2f, %.1f %% closed "
          "(p >= 0.99), n=%llu\n",
          p["mean"].get<double>(), p["max"].get<double>(), 100.0 * p["closed_share"].get<double>(),
          p["count"].get<unsigned long long>());
    }
    std::printf("performed (rows) vs recognised %s (columns), samples:\n%-*s",
                gestures ? "gesture" : "GT", label, "");
    for (std::size_t g = 0; g < classes; ++g) {
      std::printf(" %*s", width, class_name(gestures, static_cast<int>(g)).c_str());
    }
    std::printf("\n");
    for (std::size_t p = 0; p < classes; ++p) {
      std::uint64_t row_total = 0;
      for (std::size_t g = 0; g < 10; ++g) row_total += rec["confusion"][p][g].get<std::uint64_t>();
      if (row_total == 0) continue;
      std::printf("%-*s", label, class_name(gestures, static_cast<int>(p)).c_str());
      for (std::size_t g = 0; g < classes; ++g) {
        std::printf(" %*llu", width, rec["confusion"][p][g].get<unsigned long long>());
      }
      std::printf("\n");
    }
  }
  std::fflush(stdout);
}

}  // namespace
}  // namespace teleop::monitor

int main(int argc, char** argv) {
  using namespace teleop;
  using namespace teleop::monitor;
  CLI::App cli{"teleop-monitor: what flowed on every teleop/* topic, and how late"};
  app::CommonOptions common;
  app::add_common_options(cli, common);
  double duration = 0.0;
  std::string report_path;
  bool require_flow = false;
  cli.add_option("--duration", duration, "stop after S seconds (0: run until stopped)")
      ->check(CLI::NonNegativeNumber);
  cli.add_option("--report", report_path, "write the report as JSON to this file");
  double interval = 0.0;
  std::string interval_path;
  cli.add_option("--interval", interval, "with --interval-report: every S seconds (> 0)")
      ->check(CLI::PositiveNumber);
  cli.add_option("--interval-report", interval_path,
                 "append one JSON line per interval to this file: each topic's samples, lost "
                 "and latency in that interval (deploy/soak.sh reads it)");
  cli.add_flag("--require-flow", require_flow,
               "exit 3 unless every topic delivered samples and both states carried latency");
  int http_port = 0;
  std::string http_bind = "127.0.0.1";
  CLI::Option* http = cli.add_option(
      "--http", http_port,
      "serve the live web view on this TCP port (0: any free one, logged): the page, "
      "/snapshot and /events, read-only (docs/webview.md)")
      ->check(CLI::Range(0, 65535));
  cli.add_option("--http-bind", http_bind,
                 "the address --http listens on (default 127.0.0.1: this host only; the view "
                 "is read-only but shows the rig to whoever reaches it, so bind another "
                 "address only on a trusted network)")
      ->needs(http);
  std::string arm_model = "fr3";
  cli.add_option("--arm-model", arm_model,
                 "the arm the web view draws in 3-D: fr3 (default, as teleop-arm-server), tx90, "
                 "or the arm server's config FILE (config/arm/*.yaml); the page computes the "
                 "arm's forward kinematics from it")
      ->needs(http);
  std::string trace_path;
  cli.add_option("--trace", trace_path,
                 "write a CSV of the hand's joints commanded and measured and the arm's target "
                 "and flange positions, 20 rows a second, at most one hour (deploy/demo.sh "
                 "plots it); written as FILE.partial, renamed at the end");
  return app::run(cli, argc, argv, "monitor", common, [&]() -> int {
    // The monitor has no settings of its own yet: a config file may only be empty.
    if (!common.config.empty()) config::ConfigNode::load_file(common.config).finish();
    // The page's charts are Debian's Chart.js, never fetched from elsewhere: refuse the web
    // view without it, having started nothing.
    if (http->count() > 0 && !std::filesystem::is_regular_file(webview::kDebianChartJs)) {
      throw ConfigError(webview::kDebianChartJs,
                        "missing: --http serves Chart.js from Debian's libjs-chart.js "
                        "(apt-get install libjs-chart.js; deploy/setup.sh installs it)");
    }
    if (http->count() > 0 && !std::filesystem::is_regular_file(webview::kDebianThreeJs)) {
      throw ConfigError(webview::kDebianThreeJs,
                        "missing: --http serves three.js from Debian's libjs-three "
                        "(apt-get install libjs-three; deploy/setup.sh installs it)");
    }
    // The arm the page draws: a built-in model by name, or the arm server's config file
    // (loaded and checked as the arm server loads it).
    std::string model_json = "null";
    if (http->count() > 0) {
      kinematics::ArmModel model;
      std::string source;
      if (arm_model == "fr3") {
        model = kinematics::franka_fr3();
        source = "built-in fr3 (config/arm/fr3.yaml)";
      } else if (arm_model == "tx90") {
        model = kinematics::staubli_tx90();
        source = "built-in tx90 (config/arm/tx90.yaml)";
      } else if (std::filesystem::is_regular_file(arm_model)) {
        model = config::load_arm_server_config(arm_model).arm;
        source = arm_model;
      } else {
        throw ConfigError("command line", "--arm-model", "'" + arm_model + "'",
                          "fr3, tx90 or an arm server config file (config/arm/*.yaml)");
      }
      model_json = webview::arm_model_json(model, source);
    }
    // A trace that cannot be written is refused before anything starts.
    if (!trace_path.empty() && !std::ofstream(trace_path + ".partial", std::ios::trunc)) {
      throw ConfigError(trace_path + ".partial", "cannot open it for writing (--trace)");
    }
    nlohmann::json report;
    {
      MonitorComponent monitor({common.domain, common.qos, app::instance_name(common, "monitor")});
      // Declared after the monitor, so destroyed first: no snapshot of a half-destroyed one.
      std::optional<webview::WebServer> web;
      if (http->count() > 0) {
        web.emplace(
            webview::WebServerOptions{
                .bind = http_bind, .port = http_port, .model_json = model_json},
            [&monitor] { return monitor.snapshot(); });
        log::info("web view on http://", http_bind, ":", web->port(), "/ (read-only)");
      }
      std::ofstream lines;
      if (!interval_path.empty()) {
        if (interval <= 0) throw ConfigError("--interval-report", "--interval", "none", "S > 0");
        lines.open(interval_path, std::ios::app);
        if (!lines) throw ConfigError(interval_path, "cannot open it for appending");
      }
      std::optional<Trace> trace;
      if (!trace_path.empty()) trace.emplace(trace_path, monitor);
      report = monitor.run(duration, interval_path.empty() ? 0.0 : interval,
                           [&](const nlohmann::json& j) { lines << j.dump() << std::endl; });
      if (trace) trace->finish();
    }
    print_summary(report);
    print_command_sources(report);
    if (!report_path.empty()) {
      try {
        write_file_atomic(report_path, report.dump(2) + "\n");
      } catch (const Error& e) {
        log::error("cannot write the report: ", e.what());
        return app::kExitFailure;
      }
    }
    if (require_flow) {
      for (const auto& t : report["topics"]) {
        const bool state = t["topic"] == teleop::dds::kHandState.name ||
                           t["topic"] == teleop::dds::kArmState.name;
        if (t["samples"].get<std::uint64_t>() == 0 ||
            (state && t["latency_ms"]["count"].get<std::size_t>() == 0)) {
          log::error("no samples with latency on ", t["topic"].get<std::string>());
          return 3;
        }
      }
    }
    return app::kExitOk;
  });
}
