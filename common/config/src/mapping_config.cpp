#include "teleop/config/mapping_config.hpp"

#include <cmath>

namespace teleop::config {
namespace {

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
  for (int i = 0; i < 3; ++i) {
    if (!(out.wrist.workspace_min[i] < out.wrist.workspace_max[i])) {
      wrist.fail("workspace_min_m", "a box with min >= max on axis " + std::to_string(i),
                 "workspace_min_m < workspace_max_m on every axis");
    }
  }
  wrist.finish();
}

MappingConfig load_mapping_config(const std::string& path) {
  MappingConfig out;
  if (path.empty()) return out;
  ConfigNode root = ConfigNode::load_file(path);
  read_mapping_sections(root, out);
  root.finish();
  return out;
}

}  // namespace teleop::config
