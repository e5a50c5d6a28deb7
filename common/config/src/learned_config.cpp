#include "teleop/config/learned_config.hpp"

#include <array>
#include <filesystem>
#include <sstream>

#include "teleop/core/format.hpp"

namespace teleop::config {
namespace {

constexpr std::array<const char*, 6> kGroupNames{"thumb", "index",  "middle",
                                                 "ring",  "little", "spread"};

std::string resolve(const ConfigNode& node, const std::string& path) {
  const std::filesystem::path p(path);
  if (p.is_absolute()) return path;
  return std::filesystem::absolute(std::filesystem::path(node.file()).parent_path() / p)
      .lexically_normal()
      .string();
}

Check<int> index_below(int n) { return int_in_range(0, n - 1); }

/// The rows of `wp` (a `waypoints` mapping) into `out`; with `all_required`, a gesture that is
/// absent is an error, else it keeps its rows.
void read_waypoint_rows(ConfigNode& wp, gesture::Waypoints& out, bool all_required) {
  for (std::size_t i = 0; i < gesture::kGestures; ++i) {
    const std::string name(gesture::gesture_name(gesture::gesture_at(i)));
    if (all_required && !wp.has(name)) {
      wp.fail(name, "nothing",
              "a list of " + std::to_string(gesture::kWaypoints) +
                  " lists (a waypoint file holds every gesture's waypoints)");
    }
    std::vector<std::vector<double>> rows;
    wp.get_rows<double>(name, rows, gesture::kWaypoints, gesture::kMotors, in_range(0.0, 1.0));
    for (std::size_t r = 0; r < rows.size(); ++r) {
      for (std::size_t m = 0; m < gesture::kMotors; ++m) out[i][r][m] = rows[r][m];
    }
  }
  wp.finish();
}

}  // namespace

std::string default_model_dir() { return TELEOP_MODEL_DIR; }

void read_learned_sections(ConfigNode& root, LearnedMappingConfig& out) {
  ConfigNode g = root.child("gesture");
  if (g.has("model")) {
    std::string model;
    g.get<std::string>("model", model);
    out.gesture_model = resolve(g, model);
  }
  if (g.has("waypoints_file")) {
    if (g.has("waypoints")) {
      g.fail("waypoints_file", "gesture.waypoints too",
             "either gesture.waypoints_file or gesture.waypoints, not both");
    }
    std::string file;
    g.get<std::string>("waypoints_file", file);
    if (file.empty()) g.fail("waypoints_file", "''", "a waypoint file's path");
    out.waypoints_file = resolve(g, file);
    try {
      out.waypoints = load_waypoints_file(out.waypoints_file);
    } catch (const ConfigError& e) {
      // Named as this file's key, with the waypoint file's own error: the mapping file is
      // what the user gave.
      g.fail("waypoints_file", "'" + file + "'", std::string("a waypoint file: ") + e.what());
    }
  } else {
    ConfigNode wp = g.child("waypoints");
    read_waypoint_rows(wp, out.waypoints, false);
  }
  g.finish();

  ConfigNode d = root.child("direct");
  if (d.has("model")) {
    std::string model;
    d.get<std::string>("model", model);
    out.direct_model = resolve(d, model);
  }
  ConfigNode groups = d.child("groups");
  for (std::size_t i = 0; i < kGroupNames.size(); ++i) {
    ConfigNode group = groups.child(kGroupNames[i]);
    gesture::FingerGroup& fg = out.groups.at(i);
    const auto indices = [&](const char* key, std::vector<std::size_t>& v, int n) {
      if (!group.has(key)) return;
      std::vector<int> raw;
      group.get_list<int>(key, raw, std::nullopt, index_below(n));
      if (raw.empty()) group.fail(key, "an empty list", "at least one index");
      v.assign(raw.begin(), raw.end());
    };
    indices("inputs", fg.inputs, static_cast<int>(gesture::kGloveAngles));
    indices("outputs", fg.outputs, static_cast<int>(gesture::kMotors));
    group.finish();
  }
  if (const std::string why = gesture::check_finger_groups(out.groups); !why.empty()) {
    d.fail("groups", "the groups given", why);
  }
  groups.finish();
  d.finish();
}

gesture::Waypoints load_waypoints_file(const std::string& path) {
  ConfigNode root = ConfigNode::load_file(path);
  if (!root.has("gesture")) {
    root.fail("gesture", "nothing", "a mapping with the key waypoints (a waypoint file)");
  }
  ConfigNode g = root.child("gesture");
  if (!g.has("waypoints")) {
    g.fail("waypoints", "nothing", "a mapping of power, semi-power and precision");
  }
  ConfigNode wp = g.child("waypoints");
  gesture::Waypoints w{};
  read_waypoint_rows(wp, w, true);
  g.finish();
  root.finish();
  return w;
}

std::string waypoints_file_text(const gesture::Waypoints& w, const std::string& comment) {
  std::string out;
  std::istringstream lines(comment);
  for (std::string line; std::getline(lines, line);) {
    out += line.empty() ? "#\n" : "# " + line + "\n";
  }
  out += "gesture:\n  waypoints:\n";
  for (std::size_t g = 0; g < gesture::kGestures; ++g) {
    out += "    ";
    out += gesture::gesture_name(gesture::gesture_at(g));
    out += ":\n";
    for (std::size_t r = 0; r < gesture::kWaypoints; ++r) {
      out += "      - [";
      for (std::size_t m = 0; m < gesture::kMotors; ++m) {
        if (m > 0) out += ", ";
        append_double(out, w[g][r][m]);
      }
      out += "]   # p = ";
      append_double(out, static_cast<double>(r) / static_cast<double>(gesture::kWaypoints - 1), 2);
      out += "\n";
    }
  }
  return out;
}

}  // namespace teleop::config
