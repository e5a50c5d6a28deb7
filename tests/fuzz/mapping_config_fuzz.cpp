// Fuzzes the mapping configuration (teleop::config::read_mapping_sections, what
// load_mapping_config runs on a file) on arbitrary YAML text.
//
// Invariants of an accepted config: only ConfigError is ever thrown; the checks the loader
// promises hold (calibration and joint ranges ordered, layout channels inside the glove,
// thresholds in [0, 1], grasp poses inside the joint ranges); the YAML emitted from the
// parsed text loads to an equal config; and the mapping built from it maps garbage glove
// samples (out-of-range, huge, at the calibration edges) to joints inside the joint ranges,
// progress and memberships in [0, 1].

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "fuzz_support.hpp"
#include "teleop/config/mapping_config.hpp"
#include "teleop/mapping/hybrid.hpp"

namespace {

using teleop::config::ConfigNode;
using teleop::config::MappingConfig;
constexpr const char* kFile = "fuzz.yaml";

std::optional<MappingConfig> load(const std::string& text) {
  try {
    ConfigNode root = ConfigNode::parse(text, kFile);
    MappingConfig c;
    teleop::config::read_mapping_sections(root, c);
    root.finish();
    return c;
  } catch (const teleop::ConfigError& e) {
    FUZZ_CHECK(e.file() == kFile);
    return std::nullopt;
  } catch (const std::exception& e) {
    teleop::fuzz::unexpected(e, "non-ConfigError exception");
  }
}

void check_loaded(const MappingConfig& c) {
  const auto& js = c.joint_space;
  const std::size_t channels = js.layout.channel_count;
  FUZZ_CHECK(channels >= 1 && channels <= 32);
  FUZZ_CHECK(js.channel_ranges.size() == channels);
  for (const auto& r : js.channel_ranges) FUZZ_CHECK(std::isfinite(r.min) && r.min < r.max);
  for (const std::size_t idx :
       {js.layout.thumb_base, js.layout.thumb_index_abduction, js.layout.thumb_medium,
        js.layout.thumb_distal, js.layout.index_proximal, js.layout.index_medium,
        js.layout.index_distal, js.layout.index_middle_abduction, js.layout.middle_proximal,
        js.layout.middle_medium, js.layout.middle_distal, js.layout.middle_ring_abduction,
        js.layout.ring_proximal, js.layout.ring_medium, js.layout.ring_distal}) {
    FUZZ_CHECK(idx < channels);
  }
  for (const auto& r : js.joint_ranges) FUZZ_CHECK(r.min < r.max && r.min >= -3.2 && r.max <= 3.2);
  FUZZ_CHECK(c.fuzzy.tau >= 0.0 && c.fuzzy.tau <= 1.0);
  FUZZ_CHECK(c.hybrid.tau_exit <= c.hybrid.tau_enter);
  FUZZ_CHECK(c.hybrid.enter_samples >= 1);
  for (const auto& pose : c.poses.poses) {
    for (std::size_t j = 0; j < teleop::mapping::kSahJointCount; ++j) {
      FUZZ_CHECK(pose.open[j] >= js.joint_ranges[j].min && pose.open[j] <= js.joint_ranges[j].max);
      FUZZ_CHECK(pose.closed[j] >= js.joint_ranges[j].min &&
                 pose.closed[j] <= js.joint_ranges[j].max);
    }
  }
  for (int i = 0; i < 3; ++i) FUZZ_CHECK(c.wrist.workspace_min[i] < c.wrist.workspace_max[i]);
}

void check_mapping(const MappingConfig& c, teleop::mapping::MappingKind kind) {
  const auto& js = c.joint_space;
  teleop::mapping::HybridMapping mapper(kind, js, c.fuzzy, c.poses, c.hybrid);
  const std::size_t n = js.layout.channel_count;
  std::vector<std::vector<double>> samples;
  std::vector<double> lo(n), hi(n), mid(n);
  for (std::size_t i = 0; i < n; ++i) {
    lo[i] = js.channel_ranges[i].min;
    hi[i] = js.channel_ranges[i].max;
    mid[i] = lo[i] + 0.5 * (hi[i] - lo[i]);
  }
  samples = {lo, hi, mid, std::vector<double>(n, -1e300), std::vector<double>(n, 1e300), mid, hi};
  std::int64_t stamp_ns = 0;
  for (const auto& s : samples) {
    stamp_ns += 10'000'000;
    const auto r = mapper.step(s, stamp_ns);
    FUZZ_CHECK(r.has_value());  // finite samples of the right width are always mapped
    FUZZ_CHECK(r->progress >= 0.0 && r->progress <= 1.0);
    for (const double a : r->alpha) FUZZ_CHECK(a >= 0.0 && a <= 1.0);
    for (std::size_t j = 0; j < teleop::mapping::kSahJointCount; ++j) {
      FUZZ_CHECK(r->joints[j] >= js.joint_ranges[j].min && r->joints[j] <= js.joint_ranges[j].max);
    }
  }
  // Garbage is refused, never mapped.
  const std::vector<double> nan(n, std::numeric_limits<double>::quiet_NaN());
  FUZZ_CHECK(!mapper.step(nan, stamp_ns + 1).has_value());
  FUZZ_CHECK(!mapper.step(std::vector<double>(n + 1, 0.0), stamp_ns + 2).has_value());
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(teleop::fuzz::text_of(data, size));
  const std::optional<MappingConfig> config = load(text);
  if (!config) return 0;
  check_loaded(*config);

  // Round trip: the same document emitted by yaml-cpp loads to the same config.
  YAML::Emitter out;
  out << YAML::Load(text);
  FUZZ_CHECK(out.good());
  const std::optional<MappingConfig> again = load(out.c_str());
  if (!again) std::fprintf(stderr, "emitted:\n%s\n", out.c_str());
  FUZZ_CHECK(again.has_value());
  FUZZ_CHECK(*again == *config);

  for (const auto kind :
       {teleop::mapping::MappingKind::kJoint, teleop::mapping::MappingKind::kFuzzy,
        teleop::mapping::MappingKind::kHybrid}) {
    check_mapping(*config, kind);
  }
  return 0;
}
