#include "teleop/hand/hand_server_config.hpp"

#include <algorithm>
#include <string>
#include <vector>

#include "teleop/config/bus_config.hpp"
#include "teleop/config/config_node.hpp"

namespace teleop::hand {
namespace {

/// The keys in rad that override the profile's limits, safe pose and ramp speed: for a
/// profile in rad only (its own file holds another hand's).
void read_rad_overrides(config::ConfigNode& root, HandProfile& p) {
  const std::size_t n = p.joint_count();
  if (p.units != JointUnits::kRad) {
    for (const char* key : {"y_min_rad", "y_max_rad", "safe_pose_rad", "safe_pose_speed_rad_s"}) {
      if (root.has(key)) {
        root.fail(key, "a value in rad",
                  "no rad key for hand profile '" + p.name +
                      "' (motor units): its limits, safe pose and ramp speed are in its profile "
                      "(--hand FILE, docs/hands.md)");
      }
    }
    return;
  }
  std::vector<double> lo, hi, safe;
  for (const auto& j : p.joints) {
    lo.push_back(j.range.min);
    hi.push_back(j.range.max);
    safe.push_back(j.safe);
  }
  root.get_list<double>("y_min_rad", lo, n, config::in_range(-3.2, 3.2));
  root.get_list<double>("y_max_rad", hi, n, config::in_range(-3.2, 3.2));
  for (std::size_t j = 0; j < n; ++j) {
    if (!(lo[j] < hi[j])) {
      root.fail("y_min_rad[" + std::to_string(j) + "]", std::to_string(lo[j]), "y_min < y_max");
    }
    p.joints[j].range = {lo[j], hi[j]};
  }
  root.get_list<double>("safe_pose_rad", safe, n, config::in_range(-3.2, 3.2));
  for (std::size_t j = 0; j < n; ++j) {
    const Range& lim = p.joints[j].range;
    if (safe[j] < lim.min || safe[j] > lim.max) {
      // The profile's safe pose may need clamping into custom limits; a configured one must
      // be inside them.
      if (root.has("safe_pose_rad")) {
        root.fail("safe_pose_rad[" + std::to_string(j) + "]", std::to_string(safe[j]),
                  "a value within [y_min_rad, y_max_rad] of that joint (" + p.joints[j].name + ")");
      }
      safe[j] = std::clamp(safe[j], lim.min, lim.max);
    }
    p.joints[j].safe = safe[j];
  }
  root.get<double>("safe_pose_speed_rad_s", p.safe_pose_speed, config::in_range(0.01, 10.0));
}

}  // namespace

HandServerConfig load_hand_server_config(const std::string& path, const HandProfile& profile) {
  HandServerConfig config;
  config.controller.profile = profile;
  if (path.empty()) return config;
  HandControllerConfig& c = config.controller;
  CanHandConfig& k = config.can_hand;
  config::ConfigNode root = config::ConfigNode::load_file(path);
  read_rad_overrides(root, c.profile);
  root.get<double>("command_timeout_ms", c.command_timeout_ms, config::in_range(1.0, 60000.0));
  root.get<double>("safe_pose_after_ms", c.safe_pose_after_ms, config::in_range(0.0, 600000.0));
  root.get<double>("hand_heartbeat_timeout_ms", k.hand_heartbeat_timeout_ms,
                   config::in_range(10.0, 60000.0));
  // At most 200 ms: a hand holds after host_timeout_ms (500 ms) without one; two may be lost.
  root.get<double>("heartbeat_period_ms", k.heartbeat_period_ms, config::in_range(1.0, 200.0));
  c.safe_pose_resend_ms = k.heartbeat_period_ms;  // the safe pose goes out with the heartbeat
  root.get<double>("state_period_ms", c.state_period_ms, config::in_range(1.0, 10000.0));
  root.get<double>("apply_timeout_ms", c.apply_timeout_ms, config::in_range(1.0, 60000.0));
  std::string recovery = "auto";
  root.get<std::string>("bus_off_recovery", recovery, config::one_of({"auto", "manual"}));
  k.bus_off_recovery = recovery == "auto" ? BusOffRecovery::kAuto : BusOffRecovery::kManual;
  root.get<double>("bus_off_retry_ms", k.bus_off_retry_ms, config::in_range(10.0, 600000.0));
  root.get<double>("speed_limit_max_interval_ms", c.speed_limit_max_interval_ms,
                   config::in_range(1.0, 1000.0));
  config::read_bus_config(root.child("can"), config.can);
  root.finish();
  if (const auto problem = check_hand_profile(c.profile)) {
    // The rad keys moved a limit beyond what the profile's CAN scale carries.
    root.fail(problem->key, problem->value, problem->expected);
  }
  return config;
}
}  // namespace teleop::hand
