#pragma once
// Paper 2's mapping configuration: the `gesture` and `direct` sections of a mapping file
// (config/mapping/adapt_manus.yaml documents every key). Model paths are resolved against the
// directory of the file that names them; the built-in defaults are the shipped models.
//
// The 18 waypoints come from the mapping file's `gesture.waypoints` rows, or from a waypoint
// file that `gesture.waypoints_file` names (not both; docs/waypoints.md): a YAML file of the
// one key `gesture: {waypoints: {power, semi-power, precision}}`, every gesture's 6 rows of
// 12 motor commands in [0, 1], as teleop-waypoints writes it.

#include <string>
#include <vector>

#include "teleop/config/config_node.hpp"
#include "teleop/gesture/direct.hpp"
#include "teleop/gesture/gesture.hpp"

namespace teleop::config {

/// The models shipped with the project (config/models/ of the source tree).
std::string default_model_dir();

struct LearnedMappingConfig {
  std::string gesture_model = default_model_dir() + "/gesture_manus.model";
  std::string direct_model = default_model_dir() + "/direct_manus.model";
  gesture::Waypoints waypoints = gesture::default_adapt_waypoints();
  /// The waypoint file `waypoints` were read from (absolute); empty: the mapping file's rows
  /// or the built-in ones.
  std::string waypoints_file;
  std::vector<gesture::FingerGroup> groups = gesture::default_finger_groups();
  bool operator==(const LearnedMappingConfig&) const = default;
};

/// Reads the `gesture` and `direct` sections of `root` (absent keys keep their defaults).
/// @throws ConfigError naming file, key, value and expectation; also when both
/// `gesture.waypoints` and `gesture.waypoints_file` are given, or the waypoint file is bad
/// (then the error names `gesture.waypoints_file` of this file, and the waypoint file's error).
void read_learned_sections(ConfigNode& root, LearnedMappingConfig& out);

/// Reads a waypoint file: exactly `gesture.waypoints` with all three gestures, 6 rows of 12
/// values in [0, 1] each; any other key is refused.
/// @throws ConfigError naming the file and the first missing or bad key.
gesture::Waypoints load_waypoints_file(const std::string& path);

/// The text of a waypoint file holding `w` (every value written so that it reads back as the
/// same double), after `comment`'s lines as YAML comments ("# ...").
std::string waypoints_file_text(const gesture::Waypoints& w, const std::string& comment);

}  // namespace teleop::config
