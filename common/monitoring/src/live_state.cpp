#include "teleop/monitoring/live_state.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "teleop/monitoring/stats.hpp"
#include "teleop/session/session.hpp"

namespace teleop::monitoring {

void LiveState::on_hand_command(const HandCommand& c) {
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

void LiveState::on_hand_state(const HandState& s) {
  const std::lock_guard lock(mutex_);
  hand_.update(session::hand_status_name(s.status()), s.header().stamp_ns(),
               s.header().source().to_string());
  hand_joints_.assign(s.joints().begin(), s.joints().end());
}

void LiveState::on_arm_state(const ArmState& s) {
  const std::lock_guard lock(mutex_);
  arm_.update(session::arm_status_name(s.status()), s.header().stamp_ns(),
              s.header().source().to_string());
  arm_joints_.assign(s.joints().begin(), s.joints().end());
  arm_stamp_ns_ = s.header().stamp_ns();
  arm_ee_ = pose_of(s.ee_pose());
  arm_target_ = pose_of(s.target());
}

std::optional<std::pair<std::string, std::size_t>> LiveState::trace_header() const {
  const std::size_t n = commanded_joints();
  if (n == 0) return std::nullopt;
  std::string h = "t_s";
  for (const char* kind : {"commanded_", "measured_"}) {
    for (std::size_t i = 0; i < n; ++i) h += "," + std::string(kind) + std::to_string(i);
  }
  h += ",arm_target_x,arm_target_y,arm_target_z,arm_ee_x,arm_ee_y,arm_ee_z";
  return std::make_pair(h, n);
}

std::optional<std::string> LiveState::trace_row(double t_s, std::size_t joints) const {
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

std::size_t LiveState::commanded_joints() const {
  const std::lock_guard lock(mutex_);
  return command_.joints.size();
}

void LiveState::add_to(nlohmann::json& j, std::int64_t now) const {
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

LiveState::Pose7 LiveState::pose_of(const Pose& p) {
  return {p.position().x(),    p.position().y(),    p.position().z(),   p.orientation().w(),
          p.orientation().x(), p.orientation().y(), p.orientation().z()};
}

nlohmann::json LiveState::pose_json(const Pose7& p) {
  return {{"position", {p[0], p[1], p[2]}}, {"orientation", {p[3], p[4], p[5], p[6]}}};
}

void LiveState::Server::update(const char* s, std::int64_t stamp, std::string from) {
  timeline.add(s, stamp);
  if (status != s) {
    if (!status.empty()) ++changes;
    status = s;
    since_ns = stamp;
  }
  last_ns = stamp;
  source = std::move(from);
}

nlohmann::json LiveState::Server::json(std::int64_t now) const {
  if (status.empty()) return {{"status", nullptr}};
  return {{"status", status},
          {"source", source},
          {"since_ns", since_ns},
          {"since_s", static_cast<double>(now - since_ns) * 1e-9},
          {"last_state_age_s", static_cast<double>(now - last_ns) * 1e-9},
          {"changes", changes},
          {"timeline", nlohmann::json::parse(timeline.json(now))}};
}

}  // namespace teleop::monitoring
