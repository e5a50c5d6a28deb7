#include "teleop/hand/profile.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <set>

#include "teleop/core/demand.hpp"
#include "teleop/core/format.hpp"

namespace teleop::hand {

const char* joint_units_name(JointUnits units) {
  switch (units) {
    case JointUnits::kRad:
      return "rad";
    case JointUnits::kMotor:
      return "motor";
  }
  return "unknown";
}

const char* command_mode_name(CommandMode mode) {
  switch (mode) {
    case CommandMode::kJoint:
      return "joint";
    case CommandMode::kPose:
      return "pose";
    case CommandMode::kGesture:
      return "gesture";
    case CommandMode::kDirect:
      return "direct";
    case CommandMode::kUnknown:
      break;
  }
  return "unknown";
}

bool HandProfile::accepts(CommandMode mode) const {
  return std::find(modes.begin(), modes.end(), mode) != modes.end();
}

std::string HandProfile::describe() const {
  std::string s = "'" + name + "' (id " + std::to_string(id) + ": " +
                  std::to_string(joint_count()) + " joints in " +
                  (units == JointUnits::kRad ? "rad" : "motor units") + ", modes ";
  for (std::size_t i = 0; i < modes.size(); ++i) {
    s += (i == 0 ? "" : "|") + std::string(command_mode_name(modes[i]));
  }
  return s + ")";
}

HandProfile sah_profile() {
  HandProfile p;
  p.name = "sah";
  p.id = kSahProfileId;
  p.units = JointUnits::kRad;
  p.can_scale = can::kJointUnitRad;
  p.safe_pose_speed = 0.5;
  p.time_constant_ms = 0.0;
  p.modes = {CommandMode::kJoint, CommandMode::kPose};
  const auto ranges = sah_joint_ranges();
  for (std::size_t j = 0; j < kSahJointCount; ++j) {
    p.joints.push_back({std::string(sah_joint_name(j)), ranges[j], 0.0, 6.0});
  }
  return p;
}

HandProfile adapt_profile() {
  HandProfile p;
  p.name = "adapt";
  p.id = kAdaptProfileId;
  p.units = JointUnits::kMotor;
  p.can_scale = 1e-4;  // 0..1 is 0..10000 counts: 0.01 % resolution
  p.safe_pose_speed = 0.25;
  p.time_constant_ms = 50.0;
  p.modes = {CommandMode::kGesture, CommandMode::kDirect};
  for (const char* name : {"thumb_opposition", "thumb_flexion", "thumb_distal", "index_mcp",
                           "index_pip_dip", "middle_mcp", "middle_pip_dip", "ring_mcp",
                           "ring_pip_dip", "little_mcp", "little_pip_dip"}) {
    p.joints.push_back({name, {0.0, 1.0}, 0.0, 2.0});
  }
  p.joints.push_back({"finger_spread", {0.0, 1.0}, 0.5, 2.0});  // 0.5: fingers centred
  return p;
}

std::optional<HandProfile> builtin_hand_profile(std::string_view name) {
  if (name == "sah") return sah_profile();
  if (name == "adapt") return adapt_profile();
  return std::nullopt;
}

std::string builtin_hand_profile_names() { return "sah, adapt"; }

std::optional<std::string> builtin_hand_profile_name(std::uint8_t id) {
  if (id == kSahProfileId) return "sah";
  if (id == kAdaptProfileId) return "adapt";
  return std::nullopt;
}

namespace {

bool snake_case(const std::string& s) {
  return !s.empty() && s.size() <= 32 && s.front() >= 'a' && s.front() <= 'z' &&
         s.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_") == std::string::npos;
}

std::string quoted(double v) { return "'" + format_double(v) + "'"; }

}  // namespace

std::optional<ProfileProblem> check_hand_profile(const HandProfile& p) {
  if (!snake_case(p.name)) {
    return ProfileProblem{"name", "'" + p.name + "'",
                          "a snake_case name of 1 to 32 characters (a-z, 0-9, _)"};
  }
  if (p.id == can::kNoProfile) return ProfileProblem{"id", "'0'", "an integer in [1, 255]"};
  if (!(p.can_scale > 0.0) || !std::isfinite(p.can_scale)) {
    return ProfileProblem{"can_scale", quoted(p.can_scale), "a number > 0"};
  }
  if (!(p.safe_pose_speed > 0.0) || !std::isfinite(p.safe_pose_speed)) {
    return ProfileProblem{"safe_pose_speed", quoted(p.safe_pose_speed), "a number > 0"};
  }
  if (!(p.max_command_rate_hz >= 1.0 && p.max_command_rate_hz <= 10000.0)) {
    return ProfileProblem{"max_command_rate_hz", quoted(p.max_command_rate_hz),
                          "a number in [1, 10000]"};
  }
  if (!(p.time_constant_ms >= 0.0 && p.time_constant_ms <= 10000.0)) {
    return ProfileProblem{"time_constant_ms", quoted(p.time_constant_ms), "a number in [0, 10000]"};
  }
  if (p.modes.empty()) return ProfileProblem{"modes", "an empty list", "at least one mode"};
  for (std::size_t i = 0; i < p.modes.size(); ++i) {
    if (std::find(p.modes.begin(), p.modes.begin() + static_cast<std::ptrdiff_t>(i), p.modes[i]) !=
        p.modes.begin() + static_cast<std::ptrdiff_t>(i)) {
      return ProfileProblem{"modes[" + std::to_string(i) + "]",
                            std::string("'") + command_mode_name(p.modes[i]) + "'",
                            "each mode once"};
    }
  }
  if (p.joints.empty() || p.joints.size() > can::kMaxJoints) {
    return ProfileProblem{"joints", "a list of " + std::to_string(p.joints.size()),
                          "a list of 1 to " + std::to_string(can::kMaxJoints) + " joints"};
  }
  // The bus carries +-32767 counts of can_scale; motor commands are 0..1.
  const double wire = can::kMaxCount * p.can_scale;
  const bool motor = p.units == JointUnits::kMotor;
  std::set<std::string> names;
  for (std::size_t j = 0; j < p.joints.size(); ++j) {
    const JointProfile& jp = p.joints[j];
    const std::string at = "[" + std::to_string(j) + "]";
    if (!snake_case(jp.name)) {
      return ProfileProblem{"joints" + at, "'" + jp.name + "'",
                            "a snake_case name of 1 to 32 characters (a-z, 0-9, _)"};
    }
    if (!names.insert(jp.name).second) {
      return ProfileProblem{"joints" + at, "'" + jp.name + "'", "a name no other joint has"};
    }
    const Range& r = jp.range;
    if (!std::isfinite(r.min) || !std::isfinite(r.max) || !(r.min < r.max)) {
      return ProfileProblem{"min" + at, quoted(r.min),
                            "a number less than max" + at + " (" + format_double(r.max) + ")"};
    }
    if (motor && (r.min < 0.0 || r.max > 1.0)) {
      return ProfileProblem{(r.min < 0.0 ? "min" : "max") + at, quoted(r.min < 0.0 ? r.min : r.max),
                            "a motor command within [0, 1] (units: motor)"};
    }
    if (r.min < -wire || r.max > wire) {
      return ProfileProblem{(r.min < -wire ? "min" : "max") + at,
                            quoted(r.min < -wire ? r.min : r.max),
                            "within +-" + format_double(wire) + " (32767 counts of can_scale " +
                                format_double(p.can_scale) + ")"};
    }
    if (!(jp.safe >= r.min && jp.safe <= r.max)) {
      return ProfileProblem{"safe_pose" + at, quoted(jp.safe),
                            "a value within [" + format_double(r.min) + ", " +
                                format_double(r.max) + "] (min" + at + ", max" + at + " of " +
                                jp.name + ")"};
    }
    if (!(jp.max_speed > 0.0) || !std::isfinite(jp.max_speed)) {
      return ProfileProblem{"max_speed" + at, quoted(jp.max_speed), "a number > 0"};
    }
  }
  return std::nullopt;
}

JointVector::JointVector(std::size_t n, double value) : size_(n) {
  TELEOP_DEMAND(n <= can::kMaxJoints, "JointVector: at most can::kMaxJoints joints");
  std::fill_n(values_.begin(), n, value);
}

JointVector JointVector::of(std::span<const double> values) {
  JointVector v(values.size());
  std::copy(values.begin(), values.end(), v.values_.begin());
  return v;
}

bool JointVector::operator==(const JointVector& o) const {
  return size_ == o.size_ && std::equal(begin(), end(), o.begin());
}

}  // namespace teleop::hand
