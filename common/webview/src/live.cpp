#include "teleop/webview/live.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>

#include "teleop/core/error.hpp"

namespace teleop::webview {

std::string arm_model_json(const kinematics::ArmModel& model, const std::string& source) {
  if (model.joints.empty() || model.joints.size() > 16 ||
      model.limits.size() != model.joints.size()) {
    throw Error("web view: arm model '" + model.name + "' has " +
                std::to_string(model.joints.size()) + " joints and " +
                std::to_string(model.limits.size()) + " limits (expected 1 to 16 of each)");
  }
  nlohmann::json j;
  j["name"] = model.name;
  j["convention"] =
      model.convention == kinematics::DhConvention::kModified ? "modified" : "standard";
  j["dof"] = model.dof();
  j["joints"] = nlohmann::json::array();
  for (std::size_t i = 0; i < model.joints.size(); ++i) {
    const auto& d = model.joints[i];
    const auto& l = model.limits[i];
    j["joints"].push_back({{"a_m", d.a},
                           {"alpha_rad", d.alpha},
                           {"d_m", d.d},
                           {"theta_offset_rad", d.theta_offset},
                           {"q_min_rad", l.q_min},
                           {"q_max_rad", l.q_max}});
  }
  const Eigen::Matrix4d f = model.flange.matrix();
  j["flange"] = nlohmann::json::array();
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) j["flange"].push_back(f(r, c));
  }
  j["source"] = source;
  return j.dump();
}

const std::vector<double>& latency_bin_edges_ms() {
  static const std::vector<double> edges = [] {
    std::vector<double> e;
    for (int i = 0; i <= 30; ++i) e.push_back(0.01 * std::pow(10.0, i / 5.0));
    return e;
  }();
  return edges;
}

StatusTimeline::StatusTimeline(double window_s, std::size_t max_segments, double gap_s)
    : window_s_(window_s),
      max_segments_(max_segments),
      window_ns_(static_cast<std::int64_t>(window_s * 1e9)),
      gap_ns_(static_cast<std::int64_t>(gap_s * 1e9)) {
  if (!(window_s > 0 && window_s <= 3600) || max_segments < 1 || !(gap_s > 0)) {
    throw Error(
        "web view: a status timeline needs a window in (0, 3600] s, segments >= 1 "
        "and a gap > 0");
  }
}

void StatusTimeline::add(std::string_view status, std::int64_t stamp_ns) {
  if (!segments_.empty()) {
    Segment& last = segments_.back();
    if (stamp_ns < last.to_ns) return;  // out of order: the timeline only moves forward
    const bool silent = stamp_ns - last.to_ns > gap_ns_;
    if (last.status == status && !silent) {
      last.to_ns = stamp_ns;
    } else {
      // A change ends the previous status where the new one begins; after a silence the
      // previous one ends at its last state, and the gap stays visible.
      if (!silent) last.to_ns = stamp_ns;
      segments_.push_back({std::string(status), stamp_ns, stamp_ns});
    }
  } else {
    segments_.push_back({std::string(status), stamp_ns, stamp_ns});
  }
  while (segments_.size() > max_segments_) segments_.pop_front();
  while (segments_.size() > 1 && segments_.front().to_ns < stamp_ns - window_ns_) {
    segments_.pop_front();
  }
}

std::vector<StatusTimeline::Segment> StatusTimeline::segments(std::int64_t now_ns) const {
  std::vector<Segment> out;
  for (const Segment& s : segments_) {
    if (s.to_ns >= now_ns - window_ns_) out.push_back(s);
  }
  return out;
}

std::string StatusTimeline::json(std::int64_t now_ns) const {
  nlohmann::json j = nlohmann::json::array();
  for (const Segment& s : segments(now_ns)) {
    const double from = std::max(-window_s_, static_cast<double>(s.from_ns - now_ns) * 1e-9);
    j.push_back({{"status", s.status},
                 {"from_s", from},
                 {"to_s", static_cast<double>(s.to_ns - now_ns) * 1e-9}});
  }
  return j.dump();
}

}  // namespace teleop::webview
