#include "teleop/ros2_control/core.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

namespace teleop::ros2_control {

namespace {
std::string join(const std::vector<std::string>& names) {
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i) out += (i ? ", " : "") + names[i];
  return out;
}
bool contains(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}
}  // namespace

std::string NameMismatch::describe() const {
  std::string out;
  const auto add = [&out](const char* what, const std::vector<std::string>& names) {
    if (names.empty()) return;
    out += (out.empty() ? "" : "; ") + std::string(what) + " " + join(names);
  };
  add("missing", missing);
  add("extra", extra);
  add("duplicate", duplicate);
  return out;
}

const char* match_result_name(MatchResult r) {
  switch (r) {
    case MatchResult::kOk:
      return "ok";
    case MatchResult::kNameMismatch:
      return "names do not match";
    case MatchResult::kSizeMismatch:
      return "arrays of different lengths";
    case MatchResult::kNonFinite:
      return "a non-finite value";
  }
  return "unknown";
}

JointMatcher::JointMatcher(std::vector<std::string> joints, std::vector<std::string> ignored)
    : joints_(std::move(joints)), ignored_(std::move(ignored)) {}

NameMismatch JointMatcher::check(const std::vector<std::string>& names) const {
  NameMismatch m;
  std::map<std::string, int> count;
  for (const std::string& n : names) {
    if (++count[n] == 2) m.duplicate.push_back(n);
    if (count[n] == 1 && !contains(joints_, n) && !contains(ignored_, n)) m.extra.push_back(n);
  }
  for (const std::string& j : joints_) {
    if (!count.count(j)) m.missing.push_back(j);
  }
  return m;
}

MatchResult JointMatcher::extract(const std::vector<std::string>& names,
                                  const std::vector<double>& position,
                                  const std::vector<double>& velocity, std::vector<double>& q,
                                  std::vector<double>& qd) const {
  if (names != cached_names_) {
    cached_names_ = names;
    cached_ok_ = check(names).empty();
    cached_index_.assign(joints_.size(), -1);
    if (cached_ok_) {
      for (std::size_t j = 0; j < joints_.size(); ++j) {
        cached_index_[j] = static_cast<int>(
            std::find(names.begin(), names.end(), joints_[j]) - names.begin());
      }
    }
  }
  if (!cached_ok_) return MatchResult::kNameMismatch;
  if (position.size() != names.size() || (!velocity.empty() && velocity.size() != names.size())) {
    return MatchResult::kSizeMismatch;
  }
  q.resize(joints_.size());
  qd.assign(joints_.size(), 0.0);
  for (std::size_t j = 0; j < joints_.size(); ++j) {
    const auto i = static_cast<std::size_t>(cached_index_[j]);
    q[j] = position[i];
    if (!std::isfinite(q[j])) return MatchResult::kNonFinite;
    if (!velocity.empty()) {
      qd[j] = velocity[i];
      if (!std::isfinite(qd[j])) return MatchResult::kNonFinite;
    }
  }
  return MatchResult::kOk;
}

CommandGate::CommandGate(GateOptions options) : o_(std::move(options)) {}

void CommandGate::on_state(std::span<const double> q, std::int64_t now_ns) {
  measured_.assign(q.begin(), q.end());
  has_state_ = true;
  last_state_ns_ = now_ns;
}

void CommandGate::set_other_publishers(int count, const std::string& example) {
  other_publishers_ = count;
  other_example_ = example;
}

void CommandGate::set_subscribers(int count) { subscribers_ = count; }

hardware::HealthReport CommandGate::health(std::int64_t now_ns) const {
  using hardware::Health;
  if (!has_state_) return {Health::kStarting, "waiting for the first " + o_.joint_states_topic};
  const std::int64_t age_ns = now_ns - last_state_ns_;
  if (age_ns > o_.stale_ns) {
    // The same text for the whole fault, so that it is logged once when it starts.
    return {Health::kFault, o_.joint_states_topic + " stale: no valid state for more than " +
                                std::to_string(o_.stale_ns / 1'000'000) + " ms"};
  }
  if (other_publishers_ > 0 && o_.refuse_other_publishers) {
    return {Health::kFault, std::to_string(other_publishers_) + " other publisher(s) on " +
                                o_.command_topic + " (" + other_example_ + "): not commanding"};
  }
  if (subscribers_ == 0) {
    return {Health::kFault, "no subscriber on " + o_.command_topic +
                                " any more (the controller is not active)"};
  }
  return {Health::kOk, ""};
}

hardware::WriteStatus CommandGate::write(std::span<const double> q, std::span<const double> qd,
                                         const hardware::SetpointTag& tag, std::int64_t now_ns) {
  using hardware::Health;
  using hardware::WriteStatus;
  const hardware::HealthReport h = health(now_ns);
  if (h.health == Health::kStarting) {
    ++refused_writes_;
    return WriteStatus::kNotReady;
  }
  if (h.health != Health::kOk) {
    ++refused_writes_;
    return other_publishers_ > 0 && o_.refuse_other_publishers ? WriteStatus::kOtherHost
                                                                : WriteStatus::kFault;
  }
  const bool finite = std::all_of(q.begin(), q.end(), [](double v) { return std::isfinite(v); }) &&
                      std::all_of(qd.begin(), qd.end(), [](double v) { return std::isfinite(v); });
  if (q.size() != o_.joints || (!qd.empty() && qd.size() != o_.joints) || !finite) {
    ++refused_writes_;  // never a garbage command: the controller passes what it validated
    return WriteStatus::kFault;
  }
  goal_q_.assign(q.begin(), q.end());
  if (qd.empty()) {
    goal_qd_.assign(o_.joints, 0.0);
  } else {
    goal_qd_.assign(qd.begin(), qd.end());
  }
  goal_tag_ = tag;
  goal_fresh_ = true;
  return WriteStatus::kAccepted;
}

std::optional<Outgoing> CommandGate::due(std::int64_t now_ns) {
  if (health(now_ns).health != hardware::Health::kOk) {
    released_ = false;
    goal_fresh_ = false;
    return std::nullopt;
  }
  if (next_due_ns_ != 0 && now_ns < next_due_ns_) return std::nullopt;
  next_due_ns_ = (next_due_ns_ == 0 || now_ns - next_due_ns_ >= o_.period_ns)
                     ? now_ns + o_.period_ns
                     : next_due_ns_ + o_.period_ns;
  Outgoing out;
  if (!released_) {
    released_ = true;
    out.q = measured_;
    out.qd.assign(o_.joints, 0.0);
    out.measured_pose = true;
    if (!goal_fresh_) {
      goal_q_ = measured_;
      goal_qd_ = out.qd;
      goal_tag_ = {};
    }
  } else {
    out.q = goal_q_;
    out.qd = goal_qd_;
    out.tag = goal_tag_;
  }
  ++published_;
  return out;
}

}  // namespace teleop::ros2_control
