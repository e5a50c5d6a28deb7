#include "teleop/monitoring/stats.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <numbers>

#include "teleop/gesture/gesture.hpp"
#include "teleop/mapping/fuzzy.hpp"
#include "teleop/session/session.hpp"
#include "teleop/webview/live.hpp"

namespace teleop::monitoring {

nlohmann::json histogram_json(const Histogram& h) {
  return nlohmann::json::parse(h.summary().to_json());
}

// ---- TopicStats ----

void TopicStats::record(const Header& h, std::optional<std::uint64_t> applied,
                        std::int64_t now_ns) {
  const std::lock_guard lock(mutex_);
  ++total_.samples;
  ++interval_.samples;
  auto [it, first] = publishers_.try_emplace(h.source().to_string());
  Publisher& p = it->second;
  if (first) {
    p.last_seq = h.seq();
  } else {
    // Written so that last_seq + 1 cannot wrap (a seq at 2^64 - 1 is no gap before 0).
    if (h.seq() > p.last_seq && h.seq() - p.last_seq > 1) {
      total_.lost += h.seq() - p.last_seq - 1;
      interval_.lost += h.seq() - p.last_seq - 1;
    }
    if (h.seq() <= p.last_seq) ++out_of_order_;
    p.last_seq = std::max(p.last_seq, h.seq());
  }
  if (h.origin_stamp_ns() == 0) return;  // nothing applied yet
  if (applied && !p.applied.first_seen(*applied, h.origin_stamp_ns())) return;
  const double ms = static_cast<double>(now_ns - h.origin_stamp_ns()) * 1e-6;
  total_.latency_ms.add(ms);
  interval_.latency_ms.add(ms);
}

void TopicStats::count_status(const std::string& status) {
  const std::lock_guard lock(mutex_);
  ++statuses_[status];
}

nlohmann::json TopicStats::report(double duration_s) const {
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

nlohmann::json TopicStats::live() const {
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

nlohmann::json TopicStats::take_interval(double duration_s) {
  const std::lock_guard lock(mutex_);
  nlohmann::json j = counts_json(interval_, duration_s);
  interval_.samples = interval_.lost = 0;
  interval_.latency_ms.clear();
  return j;
}

std::size_t TopicStats::memory_bytes() const {
  const std::lock_guard lock(mutex_);
  std::size_t n = sizeof(*this) + total_.latency_ms.memory_bytes() +
                  interval_.latency_ms.memory_bytes() - 2 * sizeof(Histogram);
  for (const auto& [source, p] : publishers_) n += sizeof(p) + source.capacity() + 64;
  return n;
}

nlohmann::json TopicStats::counts_json(const Counts& c, double duration_s) const {
  nlohmann::json j;
  j["topic"] = name_;
  j["samples"] = c.samples;
  j["lost"] = c.lost;
  j["rate_hz"] = duration_s > 0 ? static_cast<double>(c.samples) / duration_s : 0.0;
  j["latency_ms"] = histogram_json(c.latency_ms);
  return j;
}

// ---- RecognitionStats ----

std::string class_name(bool gesture, int gt) {
  if (gt == 0) return "none";
  if (gesture) {
    return gt >= 1 && gt <= 3 ? std::string(gesture::gesture_name(static_cast<gesture::Gesture>(gt)))
                              : "unknown";
  }
  return gt >= 1 && gt <= 9 ? std::string(mapping::grasp_name(static_cast<mapping::GraspType>(gt)))
                            : "unknown";
}

void RecognitionStats::on_glove(std::int64_t stamp_ns, int performed) {
  const std::lock_guard lock(mutex_);
  if (Confusion::contains(performed)) performed_.emplace(stamp_ns, performed);
}

void RecognitionStats::on_command(std::int64_t origin_ns, int gt, MappingMode mode,
                                  double progress) {
  const std::lock_guard lock(mutex_);
  ++modes_[session::mapping_mode_name(mode)];
  if (mode == MODE_GESTURE && std::isfinite(progress)) {  // paper 2's grasp progress p
    ++progress_count_;
    progress_sum_ += progress;
    progress_max_ = std::max(progress_max_, progress);
    progress_closed_ += progress >= 0.99 ? 1 : 0;
  }
  if (Confusion::contains(gt)) recognised_.emplace(origin_ns, gt);
}

std::map<std::string, std::uint64_t> RecognitionStats::modes() {
  const std::lock_guard lock(mutex_);
  return modes_;
}

void RecognitionStats::compact(std::int64_t now_ns, std::int64_t keep_ns) {
  const std::lock_guard lock(mutex_);
  for (auto it = recognised_.begin(); it != recognised_.end();) {
    if (auto p = performed_.find(it->first); p != performed_.end()) {
      confusion_.add(p->second, it->second);
      performed_.erase(p);
      it = recognised_.erase(it);
    } else {
      it = it->first < now_ns - keep_ns ? recognised_.erase(it) : std::next(it);
    }
  }
  std::erase_if(performed_, [&](const auto& e) { return e.first < now_ns - keep_ns; });
}

nlohmann::json RecognitionStats::report() {
  compact(std::numeric_limits<std::int64_t>::max(), 0);
  const std::lock_guard lock(mutex_);
  nlohmann::json j;
  j["modes"] = modes_;
  if (confusion_.total() > 0) j["confusion"] = confusion_.counts;  // [performed][recognised]
  if (progress_count_ > 0) {
    const auto n = static_cast<double>(progress_count_);
    j["progress"] = {{"count", progress_count_},
                     {"mean", progress_sum_ / n},
                     {"max", progress_max_},
                     {"closed_share", static_cast<double>(progress_closed_) / n}};
  }
  return j;
}

RecognitionStats::Confusion RecognitionStats::confusion() const {
  const std::lock_guard lock(mutex_);
  return confusion_;
}

// ---- ArmTrackingStats ----

double position_error(const Pose& a, const Pose& b) {
  const double dx = a.position().x() - b.position().x();
  const double dy = a.position().y() - b.position().y();
  const double dz = a.position().z() - b.position().z();
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

double orientation_error_rad(const Pose& a, const Pose& b) {
  const double dot = a.orientation().w() * b.orientation().w() +
                     a.orientation().x() * b.orientation().x() +
                     a.orientation().y() * b.orientation().y() +
                     a.orientation().z() * b.orientation().z();
  return 2.0 * std::acos(std::min(1.0, std::abs(dot)));
}

void ArmTrackingStats::on_state(const ArmState& s) {
  const std::lock_guard lock(mutex_);
  Events& e = events_[s.header().source().to_string()];
  e = {s.refused_commands(), s.joint_limit_events(), s.velocity_limit_events(),
       s.singularity_events()};
  if (s.status() != ARM_TRACKING) return;
  position_mm_.add(1e3 * position_error(s.target(), s.ee_pose()));
  orientation_deg_.add(orientation_error_rad(s.target(), s.ee_pose()) * 180.0 / std::numbers::pi);
  min_manipulability_ = std::min(min_manipulability_, s.manipulability());
}

nlohmann::json ArmTrackingStats::report() const {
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

// ---- CommandSourceStats ----

void CommandSourceStats::on_state(const std::string& source, std::uint32_t writers) {
  const std::lock_guard lock(mutex_);
  max_writers_ = std::max(max_writers_, writers);
  if (source.empty()) return;  // no command applied yet
  if (sources_.empty() || sources_.back().first != source) {
    if (!sources_.empty()) ++changes_;
    if (sources_.size() < kMaxSources) sources_.emplace_back(source, 0);
  }
  if (sources_.back().first == source) ++sources_.back().second;
}

nlohmann::json CommandSourceStats::report() const {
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

// ---- HeadsetLatency ----

void HeadsetLatency::on_glove(const Header& h) {
  if (h.origin_stamp_ns() == 0) return;
  const std::lock_guard lock(mutex_);
  auto it = glove_ms_.find(h.source().to_string());
  if (it == glove_ms_.end()) {
    if (glove_ms_.size() >= kMaxSources) return;
    it = glove_ms_.emplace(h.source().to_string(), Histogram(kLatencyMs)).first;
  }
  it->second.add(static_cast<double>(h.stamp_ns() - h.origin_stamp_ns()) * 1e-6);
}

void HeadsetLatency::on_wrist(const Header& h) {
  const std::lock_guard lock(mutex_);
  const std::string source = h.source().to_string();
  if (wrist_sources_.size() >= kMaxSources ||
      std::find(wrist_sources_.begin(), wrist_sources_.end(), source) != wrist_sources_.end()) {
    return;
  }
  wrist_sources_.push_back(source);
}

bool HeadsetLatency::headset() const { return !report().is_null(); }

nlohmann::json HeadsetLatency::report() const {
  const std::lock_guard lock(mutex_);
  for (const auto& [source, h] : glove_ms_) {
    if (std::find(wrist_sources_.begin(), wrist_sources_.end(), source) == wrist_sources_.end()) {
      continue;
    }
    return {{"source", source}, {"frame_to_glove_ms", histogram_json(h)}};
  }
  return nullptr;
}

}  // namespace teleop::monitoring
