#include "teleop/config/mapping_config.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "teleop/core/format.hpp"

namespace teleop::config {
namespace {

/// A number as the messages print it (shortest form that reads back the same).
std::string number(double v) { return format_double(v); }

std::string grasp_names() {
  std::string list;
  for (std::size_t i = 0; i < mapping::kGraspTypeCount; ++i) {
    list += (i ? "|" : "") + std::string(mapping::grasp_name(mapping::grasp_at(i)));
  }
  return list;
}

void read_weights(ConfigNode weights, mapping::FuzzyConfig& f) {
  constexpr std::array<const char*, 4> kFingers{"thumb", "index", "middle", "ring"};
  for (std::size_t i = 0; i < kFingers.size(); ++i) {
    mapping::FlexionWeights& w = f.weights[i];
    std::array<double, 3> a{w.a1, w.a2, w.a3};
    weights.get_array<double, 3>(kFingers[i], a, non_negative());
    w = {a[0], a[1], a[2]};
  }
  weights.finish();
}

void read_edge(ConfigNode& sets, const char* key, mapping::Edge& e) {
  std::array<double, 2> ab{e.a, e.b};
  sets.get_array<double, 2>(key, ab, in_range(0.0, 1.0));
  if (!(ab[0] < ab[1])) {
    sets.fail(key, "[" + number(ab[0]) + ", " + number(ab[1]) + "]", "an edge [a, b] with a < b");
  }
  e = {ab[0], ab[1]};
}

void read_optional_edge(ConfigNode& sets, const char* key, std::optional<mapping::Edge>& e) {
  if (!sets.has(key)) return;
  mapping::Edge edge = e.value_or(mapping::Edge{});
  read_edge(sets, key, edge);
  e = edge;
}

void read_edges(ConfigNode edges, mapping::FuzzyConfig& f) {
  for (std::size_t v = 0; v < mapping::kFuzzyVariableCount; ++v) {
    ConfigNode sets = edges.child(std::string(mapping::fuzzy_variable_name(v)));
    mapping::VariableSets& s = f.sets[v];
    read_edge(sets, "a_falls", s.a_falls);
    read_edge(sets, "b_rises", s.b_rises);
    read_optional_edge(sets, "b_falls", s.b_falls);
    read_optional_edge(sets, "c_rises", s.c_rises);
    sets.finish();
  }
  edges.finish();
}

/// One rule from its text, "B A A C C - - -> TIe" (Fig. 14's row: seven antecedents in the
/// order V_R^T, V_F^T, V_F^I, V_F^M, V_F^R, V_A^IM, V_A^MR, then the grasp).
mapping::FuzzyRule parse_rule(const ConfigNode& fuzzy, const std::string& key,
                              const std::string& text, const mapping::FuzzyConfig& f) {
  std::istringstream in(text);
  std::vector<std::string> words;
  for (std::string w; in >> w;) words.push_back(w);
  const std::size_t n = mapping::kFuzzyVariableCount;
  if (words.size() != n + 2 || words[n] != "->") {
    fuzzy.fail(key, "'" + text + "'",
               "7 antecedents (A, B, C or - for V_R^T V_F^T V_F^I V_F^M V_F^R V_A^IM V_A^MR), "
               "'->' and a grasp type, e.g. 'B A A C C - - -> TIe'");
  }
  mapping::FuzzyRule rule;
  bool any = false;
  for (std::size_t v = 0; v < n; ++v) {
    const std::string& w = words[v];
    const std::string variable(mapping::fuzzy_variable_name(v));
    const bool has_c = f.sets[v].c_rises.has_value();
    const std::string letters = has_c ? "A|B|C|-" : "A|B|- (" + variable + " has no set C)";
    if (w.size() != 1 || std::string("ABC-").find(w[0]) == std::string::npos ||
        (w[0] == 'C' && !has_c)) {
      fuzzy.fail(key, "'" + w + "' for " + variable, "one of " + letters);
    }
    rule.when[v] = static_cast<mapping::Term>(w[0]);
    any = any || w[0] != '-';
  }
  if (!any) fuzzy.fail(key, "'" + text + "'", "at least one antecedent other than -");
  const std::optional<mapping::GraspType> g = mapping::grasp_from_name(words[n + 1]);
  if (!g || *g == mapping::GraspType::kNone) {
    fuzzy.fail(key, "'" + words[n + 1] + "'", "a grasp type, one of " + grasp_names());
  }
  rule.then = *g;
  return rule;
}

void read_fuzzy(ConfigNode fuzzy, mapping::FuzzyConfig& f) {
  read_weights(fuzzy.child("weights"), f);
  fuzzy.get<double>("proximal_gain", f.proximal_gain, in_range(0.0, 1000.0));
  read_edges(fuzzy.child("edges"), f);
  if (fuzzy.has("rules")) {
    std::vector<std::string> texts;
    fuzzy.get_list<std::string>("rules", texts, std::nullopt);
    if (texts.empty()) fuzzy.fail("rules", "an empty list", "at least one rule");
    std::vector<mapping::FuzzyRule> rules;
    for (std::size_t i = 0; i < texts.size(); ++i) {
      rules.push_back(parse_rule(fuzzy, "rules[" + std::to_string(i) + "]", texts[i], f));
    }
    f.rules = std::move(rules);
  } else {
    // The default rules may name a C that edited edges took away.
    for (std::size_t i = 0; i < f.rules.size(); ++i) {
      for (std::size_t v = 0; v < mapping::kFuzzyVariableCount; ++v) {
        if (f.rules[i].when[v] == mapping::Term::kC && !f.sets[v].c_rises) {
          fuzzy.fail("rules[" + std::to_string(i) + "]", "C for " +
                         std::string(mapping::fuzzy_variable_name(v)) + " (the default)",
                     "a set the variable has");
        }
      }
    }
  }
  fuzzy.get<double>("tau", f.tau, in_range(0.0, 1.0));
  fuzzy.finish();
}

void read_poses(ConfigNode poses, mapping::PoseConfig& p,
                const std::array<mapping::Range, mapping::kSahJointCount>& ranges) {
  for (std::size_t i = 0; i < mapping::kGraspTypeCount; ++i) {
    const std::string name(mapping::grasp_name(mapping::grasp_at(i)));
    const bool given = poses.has(name);
    ConfigNode pose = poses.child(name);
    mapping::GraspPose& gp = p.poses[i];
    const auto limits = [&](const char* key, mapping::SahJoints& joints) {
      const bool from_file = pose.has(key);
      pose.get_array<double, mapping::kSahJointCount>(key, joints);
      for (std::size_t j = 0; j < mapping::kSahJointCount; ++j) {
        const mapping::Range& r = ranges[j];
        if (!(joints[j] >= r.min && joints[j] <= r.max)) {
          const std::string at = std::string(key) + "[" + std::to_string(j) + "]";
          const ConfigNode& where = given ? pose : poses;
          where.fail(given ? at : name + "." + at,
                     number(joints[j]) + (from_file ? "" : " (the default)"),
                     "a value within sah joint " + std::to_string(j) + "'s range [" +
                         number(r.min) + ", " + number(r.max) + "] rad");
        }
      }
    };
    limits("open", gp.open);
    limits("closed", gp.closed);
    pose.finish();
  }
  poses.finish();
}

void read_hybrid(ConfigNode hybrid, mapping::HybridConfig& h) {
  std::string mode(mapping::switch_mode_name(h.mode));
  hybrid.get<std::string>("mode", mode, one_of({"stateless", "latched"}));
  h.mode = *mapping::switch_mode_from_name(mode);
  hybrid.get<double>("tau_enter", h.tau_enter, in_range(0.0, 1.0));
  hybrid.get<double>("tau_exit", h.tau_exit, in_range(0.0, 1.0));
  if (h.tau_exit > h.tau_enter) {
    hybrid.fail("tau_exit", number(h.tau_exit),
                "tau_exit <= tau_enter (tau_enter is " + number(h.tau_enter) + ")");
  }
  hybrid.get<int>("enter_samples", h.enter_samples, int_in_range(1, 10000));
  hybrid.get<double>("k_release", h.k_release, in_range(0.0, 1.0));
  hybrid.get<double>("blend_s", h.blend_s, in_range(0.0, 60.0));
  hybrid.get<double>("max_joint_speed_rad_s", h.max_joint_speed_rad_s, non_negative());
  hybrid.finish();
}

void read_layout(ConfigNode glove, mapping::GloveLayout& l) {
  int channels = static_cast<int>(l.channel_count);
  glove.get<int>("channels", channels, int_in_range(1, 32));
  l.channel_count = static_cast<std::size_t>(channels);
  ConfigNode layout = glove.child("layout");
  const auto index = [&](const char* key, std::size_t& field) {
    int v = static_cast<int>(field);
    layout.get<int>(key, v, int_in_range(0, channels - 1));
    // A default index can fall outside a smaller glove too: name the key either way.
    if (v >= channels) {
      layout.fail(key, std::to_string(v) + " (the default)",
                  "a channel below glove.channels = " + std::to_string(channels));
    }
    field = static_cast<std::size_t>(v);
  };
  index("thumb_base", l.thumb_base);
  index("thumb_index_abduction", l.thumb_index_abduction);
  index("thumb_medium", l.thumb_medium);
  index("thumb_distal", l.thumb_distal);
  index("index_proximal", l.index_proximal);
  index("index_medium", l.index_medium);
  index("index_distal", l.index_distal);
  index("index_middle_abduction", l.index_middle_abduction);
  index("middle_proximal", l.middle_proximal);
  index("middle_medium", l.middle_medium);
  index("middle_distal", l.middle_distal);
  index("middle_ring_abduction", l.middle_ring_abduction);
  index("ring_proximal", l.ring_proximal);
  index("ring_medium", l.ring_medium);
  index("ring_distal", l.ring_distal);
  layout.finish();
  glove.finish();
}

void read_calibration(ConfigNode cal, mapping::JointSpaceConfig& c) {
  const std::size_t n = c.layout.channel_count;
  if (c.channel_ranges.size() != n) c.channel_ranges.assign(n, mapping::Range{0.0, 255.0});
  std::vector<double> lo(n), hi(n);
  for (std::size_t i = 0; i < n; ++i) {
    lo[i] = c.channel_ranges[i].min;
    hi[i] = c.channel_ranges[i].max;
  }
  cal.get_list<double>("x_min", lo, n);
  cal.get_list<double>("x_max", hi, n);
  for (std::size_t i = 0; i < n; ++i) {
    if (!(lo[i] < hi[i])) {
      cal.fail("x_min[" + std::to_string(i) + "]", std::to_string(lo[i]),
               "x_min < x_max (x_max[" + std::to_string(i) + "] is " + std::to_string(hi[i]) +
                   ")");
    }
    c.channel_ranges[i] = {lo[i], hi[i]};
  }
  cal.finish();
}

}  // namespace

void read_mapping_sections(ConfigNode& root, MappingConfig& out) {
  mapping::JointSpaceConfig& js = out.joint_space;
  read_layout(root.child("glove"), js.layout);
  read_calibration(root.child("calibration"), js);

  ConfigNode sah = root.child("sah");
  std::vector<double> lo(mapping::kSahJointCount), hi(mapping::kSahJointCount);
  for (std::size_t j = 0; j < mapping::kSahJointCount; ++j) {
    lo[j] = js.joint_ranges[j].min;
    hi[j] = js.joint_ranges[j].max;
  }
  sah.get_list<double>("y_min_rad", lo, mapping::kSahJointCount, in_range(-3.2, 3.2));
  sah.get_list<double>("y_max_rad", hi, mapping::kSahJointCount, in_range(-3.2, 3.2));
  for (std::size_t j = 0; j < mapping::kSahJointCount; ++j) {
    if (!(lo[j] < hi[j])) {
      sah.fail("y_min_rad[" + std::to_string(j) + "]", std::to_string(lo[j]),
               "y_min < y_max (y_max_rad[" + std::to_string(j) + "] is " +
                   std::to_string(hi[j]) + ")");
    }
    js.joint_ranges[j] = {lo[j], hi[j]};
  }
  sah.finish();

  ConfigNode joint = root.child("joint_space");
  joint.get<double>("mu_deg", js.mu_deg, in_range(0.0, 30.0));
  joint.finish();

  read_fuzzy(root.child("fuzzy"), out.fuzzy);
  read_poses(root.child("poses"), out.poses, js.joint_ranges);
  read_hybrid(root.child("hybrid"), out.hybrid);

  ConfigNode wrist = root.child("wrist");
  const auto vec3 = [&](const char* key, Eigen::Vector3d& v) {
    std::array<double, 3> a{v.x(), v.y(), v.z()};
    wrist.get_array<double, 3>(key, a);
    v = Eigen::Vector3d(a[0], a[1], a[2]);
  };
  vec3("tracker_origin_m", out.wrist.tracker_origin);
  vec3("arm_origin_m", out.wrist.arm_origin);
  vec3("workspace_min_m", out.wrist.workspace_min);
  vec3("workspace_max_m", out.wrist.workspace_max);
  wrist.get<double>("translation_scale", out.wrist.translation_scale, in_range(0.01, 100.0));
  std::string mode = out.wrist.mode == mapping::WristMode::kRelative ? "relative" : "absolute";
  wrist.get<std::string>("mode", mode, one_of({"relative", "absolute"}));
  out.wrist.mode = mode == "relative" ? mapping::WristMode::kRelative : mapping::WristMode::kAbsolute;
  if (wrist.has("tracker_to_base_rpy_rad")) {
    std::array<double, 3> rpy{0.0, 0.0, 0.0};
    wrist.get_array<double, 3>("tracker_to_base_rpy_rad", rpy, in_range(-7.0, 7.0));
    out.wrist.tracker_to_base = Eigen::AngleAxisd(rpy[2], Eigen::Vector3d::UnitZ()) *
                                Eigen::AngleAxisd(rpy[1], Eigen::Vector3d::UnitY()) *
                                Eigen::AngleAxisd(rpy[0], Eigen::Vector3d::UnitX());
  }
  wrist.get<double>("max_linear_speed", out.wrist.max_linear_speed, in_range(0.001, 5.0));
  wrist.get<double>("max_angular_speed", out.wrist.max_angular_speed, in_range(0.001, 20.0));
  wrist.get<double>("max_step_s", out.wrist.max_step_s, in_range(0.001, 1.0));
  for (int i = 0; i < 3; ++i) {
    if (!(out.wrist.workspace_min[i] < out.wrist.workspace_max[i])) {
      wrist.fail("workspace_min_m", "a box with min >= max on axis " + std::to_string(i),
                 "workspace_min_m < workspace_max_m on every axis");
    }
  }
  wrist.finish();
  read_learned_sections(root, out.learned);
}

bool MappingConfig::operator==(const MappingConfig& o) const {
  const auto& w = wrist;
  const auto& v = o.wrist;
  return joint_space == o.joint_space && fuzzy == o.fuzzy && poses == o.poses &&
         hybrid == o.hybrid && w.tracker_origin == v.tracker_origin &&
         w.arm_origin == v.arm_origin && w.translation_scale == v.translation_scale &&
         w.workspace_min == v.workspace_min && w.workspace_max == v.workspace_max &&
         w.mode == v.mode && w.tracker_to_base.coeffs() == v.tracker_to_base.coeffs() &&
         w.max_linear_speed == v.max_linear_speed && w.max_angular_speed == v.max_angular_speed &&
         w.max_step_s == v.max_step_s &&
         learned == o.learned;
}

MappingConfig load_mapping_config(const std::string& path) {
  MappingConfig out;
  if (path.empty()) return out;
  ConfigNode root = ConfigNode::load_file(path);
  read_mapping_sections(root, out);
  root.finish();
  return out;
}

std::string apply_calibration_file(const std::string& path, MappingConfig& config) {
  ConfigNode root = ConfigNode::load_file(path);
  std::string user;
  root.get<std::string>("user", user);
  // What teleop-calibrate records beside the ranges; read so that the file stays strict.
  std::string created, source;
  int samples = 0;
  double min_span = 0.0;
  std::vector<double> percentiles;
  std::vector<int> unmoved;
  root.get<std::string>("created", created);
  root.get<std::string>("source", source);
  root.get<int>("samples", samples, int_in_range(0, 1 << 30));
  root.get<double>("min_span", min_span, non_negative());
  root.get_list<double>("percentiles", percentiles, 2, in_range(0.0, 100.0));
  root.get_list<int>("unmoved_channels", unmoved, std::nullopt);
  if (!root.has("calibration")) root.fail("calibration", "nothing", "a calibration section with x_min and x_max");
  read_calibration(root.child("calibration"), config.joint_space);
  root.finish();
  return user.empty() ? path : user;
}

std::string resolve_calibration(const std::string& file_or_user) {
  std::error_code ec;
  if (std::filesystem::is_regular_file(file_or_user, ec)) return file_or_user;
  const std::string by_user = "config/calibration/" + file_or_user + ".yaml";
  if (std::filesystem::is_regular_file(by_user, ec)) return by_user;
  throw ConfigError("--calibration", "--calibration", file_or_user,
                    "a calibration file, or a user with " + by_user);
}

std::string apply_calibration_option(const std::string& file_or_user,
                                     const std::string& mapping_config_path,
                                     MappingConfig& config) {
  if (!file_or_user.empty()) {
    const std::string path = resolve_calibration(file_or_user);
    const std::string user = apply_calibration_file(path, config);
    return user + " (" + path + ")";
  }
  const mapping::JointSpaceConfig nominal;
  if (config.joint_space.channel_ranges == nominal.channel_ranges) return "none (nominal 0..255)";
  return "from " + mapping_config_path;
}

}  // namespace teleop::config
