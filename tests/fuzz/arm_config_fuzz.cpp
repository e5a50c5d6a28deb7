// Fuzzes the arm server's configuration (teleop::config::load_arm_server_config) on arbitrary
// YAML text, written to a scratch file as the arm server reads it.
//
// Invariants of an accepted config: only ConfigError is thrown, naming the file; the arm has
// 1..16 joints with ordered limits and positive speed limits, home and posture inside them,
// rates and the workspace box as the loader promises; the flange pose at home is finite (an
// arm server must not publish NaN poses from a config it accepted); and the YAML emitted from
// the parsed text loads to an equal config.

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <optional>
#include <string>

#include "fuzz_support.hpp"
#include "teleop/config/arm_config.hpp"
#include "teleop/kinematics/arm_model.hpp"

namespace {

using teleop::config::ArmServerConfig;

std::optional<ArmServerConfig> load(const std::string& path) {
  try {
    return teleop::config::load_arm_server_config(path);
  } catch (const teleop::ConfigError& e) {
    FUZZ_CHECK(e.file() == path);
    return std::nullopt;
  } catch (const std::exception& e) {
    teleop::fuzz::unexpected(e, "non-ConfigError exception");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = (teleop::fuzz::scratch_dir() / "arm.yaml").string();
  const std::string text(teleop::fuzz::text_of(data, size));
  teleop::fuzz::write_file(path, text);
  const std::optional<ArmServerConfig> c = load(path);
  if (!c) return 0;

  const auto& arm = c->arm;
  const int dof = arm.dof();
  FUZZ_CHECK(dof >= 1 && dof <= 16);
  FUZZ_CHECK(arm.limits.size() == arm.joints.size());
  for (const auto& l : arm.limits) FUZZ_CHECK(l.q_min < l.q_max && l.qd_max > 0.0);
  FUZZ_CHECK(c->home.size() == dof && c->posture.size() == dof);
  FUZZ_CHECK(arm.within_limits(c->home));
  FUZZ_CHECK(arm.within_limits(c->posture));
  FUZZ_CHECK(c->rate_hz >= 100.0 && c->rate_hz <= 10000.0);
  FUZZ_CHECK(c->stop_time_s > 0.0);
  for (int i = 0; i < 3; ++i) FUZZ_CHECK(c->workspace_min[i] < c->workspace_max[i]);
  const Eigen::Isometry3d flange = teleop::kinematics::forward_kinematics(arm, c->home);
  FUZZ_CHECK(flange.matrix().allFinite());

  YAML::Emitter out;
  out << YAML::Load(text);
  FUZZ_CHECK(out.good());
  teleop::fuzz::write_file(path, out.c_str());
  const std::optional<ArmServerConfig> again = load(path);
  if (!again) std::fprintf(stderr, "emitted:\n%s\n", out.c_str());
  FUZZ_CHECK(again.has_value());
  FUZZ_CHECK(*again == *c);
  return 0;
}
