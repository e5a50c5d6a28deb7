#include "teleop/ros2/convert.hpp"

#include <limits>
#include <map>

namespace teleop::ros2 {

namespace {

constexpr std::int64_t kNsPerS = 1'000'000'000;

/// The project's Header -> std_msgs/Header + seq, origin_stamp_ns, source.
template <typename Ros>
std::string header_to_ros(const Header& h, Ros& out) {
  if (std::string e = to_ros_time(h.stamp_ns(), out.header().stamp()); !e.empty()) {
    return "header.stamp_ns: " + e;
  }
  out.header().frame_id("");
  out.seq(h.seq());
  out.origin_stamp_ns(h.origin_stamp_ns());
  out.source(h.source());
  return {};
}

template <typename Ros>
std::string header_from_ros(const Ros& in, Header& h) {
  std::int64_t stamp = 0;
  if (std::string e = from_ros_time(in.header().stamp(), stamp); !e.empty()) {
    return "header.stamp: " + e;
  }
  h.stamp_ns(stamp);
  h.seq(in.seq());
  h.origin_stamp_ns(in.origin_stamp_ns());
  h.source(in.source());
  return {};
}

/// An enum field's uint8 value back to the enum, when `value` <= `last`.
template <typename Enum>
std::string enum_from_ros(const char* field, std::uint8_t value, Enum last, Enum& out) {
  if (value > static_cast<std::uint32_t>(last)) {
    return std::string(field) + ": " + std::to_string(value) + " is none of its constants (0.." +
           std::to_string(static_cast<std::uint32_t>(last)) + ")";
  }
  out = static_cast<Enum>(value);
  return {};
}

void pose_to_ros(const Pose& in, geometry_msgs::msg::dds_::Pose_& out) {
  out.position().x(in.position().x());
  out.position().y(in.position().y());
  out.position().z(in.position().z());
  out.orientation().x(in.orientation().x());
  out.orientation().y(in.orientation().y());
  out.orientation().z(in.orientation().z());
  out.orientation().w(in.orientation().w());
}

void pose_from_ros(const geometry_msgs::msg::dds_::Pose_& in, Pose& out) {
  out.position().x(in.position().x());
  out.position().y(in.position().y());
  out.position().z(in.position().z());
  out.orientation().w(in.orientation().w());
  out.orientation().x(in.orientation().x());
  out.orientation().y(in.orientation().y());
  out.orientation().z(in.orientation().z());
}

}  // namespace

std::string ros_topic_name(const std::string& topic) { return "rt/" + topic; }

std::string to_ros_time(std::int64_t stamp_ns, RosTime& out) {
  std::int64_t sec = stamp_ns / kNsPerS;
  std::int64_t nsec = stamp_ns % kNsPerS;
  if (nsec < 0) {  // C++ truncates toward zero: floor for stamps before the epoch
    nsec += kNsPerS;
    --sec;
  }
  if (sec < std::numeric_limits<std::int32_t>::min() ||
      sec > std::numeric_limits<std::int32_t>::max()) {
    return std::to_string(stamp_ns) +
           " ns is outside builtin_interfaces/Time (int32 seconds, 1901..2038)";
  }
  out.sec(static_cast<std::int32_t>(sec));
  out.nanosec(static_cast<std::uint32_t>(nsec));
  return {};
}

std::string from_ros_time(const RosTime& t, std::int64_t& stamp_ns) {
  if (t.nanosec() >= kNsPerS) {
    return "nanosec " + std::to_string(t.nanosec()) + " is not below 1000000000";
  }
  stamp_ns = static_cast<std::int64_t>(t.sec()) * kNsPerS + t.nanosec();
  return {};
}

// One table per topic type: every field after the header, in idl/teleop.idl's order, with how
// it crosses (COPY: same type on both sides; ENUM: a uint8 on the wire, checked against the
// enum's last enumerator when read; POSE: geometry_msgs/Pose, quaternion fields by name). Both
// directions and converted_fields() are expanded from the one table, so a field cannot be
// carried one way only; tests/unit/ros2/convert_test.cpp checks each table against the IDL
// files, so a field added there and not here fails the test.
#define TELEOP_GLOVE_SAMPLE_FIELDS(COPY, ENUM, POSE) \
  ENUM(model, GLOVE_CYBERGLOVE_RAW18)                \
  COPY(values)                                       \
  COPY(performed)

#define TELEOP_WRIST_POSE_FIELDS(COPY, ENUM, POSE) \
  POSE(pose)                                       \
  COPY(deadman)

#define TELEOP_HAND_COMMAND_FIELDS(COPY, ENUM, POSE) \
  ENUM(mode, MODE_DIRECT)                            \
  COPY(grasp_type)                                   \
  COPY(progress)                                     \
  COPY(alpha)                                        \
  COPY(joints)

#define TELEOP_ARM_COMMAND_FIELDS(COPY, ENUM, POSE) \
  POSE(target)                                      \
  COPY(engaged)

#define TELEOP_HAND_STATE_FIELDS(COPY, ENUM, POSE) \
  ENUM(status, HAND_UNCONFIRMED)                   \
  COPY(applied_command_seq)                        \
  COPY(joints)                                     \
  COPY(command_source)                             \
  COPY(command_writers)                            \
  COPY(speed_limited)                              \
  COPY(rate_dropped)

#define TELEOP_ARM_STATE_FIELDS(COPY, ENUM, POSE) \
  ENUM(status, ARM_FAULT)                         \
  COPY(applied_command_seq)                       \
  COPY(joints)                                    \
  POSE(ee_pose)                                   \
  POSE(target)                                    \
  COPY(joint_velocities)                          \
  COPY(manipulability)                            \
  COPY(refused_commands)                          \
  COPY(joint_limit_events)                        \
  COPY(velocity_limit_events)                     \
  COPY(singularity_events)                        \
  COPY(command_source)                            \
  COPY(command_writers)

#define TELEOP_COLLECT_PROMPT_FIELDS(COPY, ENUM, POSE) \
  COPY(step)                                           \
  COPY(steps)                                          \
  ENUM(kind, COLLECT_DIRECT)                           \
  COPY(gesture)                                        \
  COPY(level)                                          \
  COPY(repetition)                                     \
  ENUM(phase, COLLECT_DONE)                            \
  COPY(phase_s)                                        \
  COPY(phase_elapsed_s)                                \
  COPY(motors)

// The expansions of a table entry, one set per direction and one for the names.
#define TELEOP_TO_COPY(field) out.field(in.field());
#define TELEOP_TO_ENUM(field, last) out.field(static_cast<std::uint8_t>(in.field()));
#define TELEOP_TO_POSE(field) pose_to_ros(in.field(), out.field());
#define TELEOP_FROM_COPY(field) out.field(in.field());
#define TELEOP_FROM_ENUM(field, last)                                             \
  if (std::string e = enum_from_ros(#field, in.field(), last, out.field()); !e.empty()) { \
    return e;                                                                     \
  }
#define TELEOP_FROM_POSE(field) pose_from_ros(in.field(), out.field());
#define TELEOP_NAME_COPY(field) #field,
#define TELEOP_NAME_ENUM(field, last) #field,
#define TELEOP_NAME_POSE(field) #field,

// NOLINTBEGIN(bugprone-macro-parentheses): Type is a type name, never an expression.
#define TELEOP_CONVERSIONS(Type, FIELDS)                                                 \
  std::string to_ros(const Type& in, rmsg::Type##_& out) {                               \
    if (std::string e = header_to_ros(in.header(), out); !e.empty()) return e;           \
    FIELDS(TELEOP_TO_COPY, TELEOP_TO_ENUM, TELEOP_TO_POSE)                               \
    return {};                                                                           \
  }                                                                                      \
  std::string from_ros(const rmsg::Type##_& in, Type& out) {                             \
    if (std::string e = header_from_ros(in, out.header()); !e.empty()) return e;         \
    FIELDS(TELEOP_FROM_COPY, TELEOP_FROM_ENUM, TELEOP_FROM_POSE)                         \
    return {};                                                                           \
  }

// NOLINTEND(bugprone-macro-parentheses)

TELEOP_CONVERSIONS(GloveSample, TELEOP_GLOVE_SAMPLE_FIELDS)
TELEOP_CONVERSIONS(WristPose, TELEOP_WRIST_POSE_FIELDS)
TELEOP_CONVERSIONS(HandCommand, TELEOP_HAND_COMMAND_FIELDS)
TELEOP_CONVERSIONS(ArmCommand, TELEOP_ARM_COMMAND_FIELDS)
TELEOP_CONVERSIONS(HandState, TELEOP_HAND_STATE_FIELDS)
TELEOP_CONVERSIONS(ArmState, TELEOP_ARM_STATE_FIELDS)
TELEOP_CONVERSIONS(CollectPrompt, TELEOP_COLLECT_PROMPT_FIELDS)

#define TELEOP_NAMES(FIELDS) \
  std::vector<std::string> { FIELDS(TELEOP_NAME_COPY, TELEOP_NAME_ENUM, TELEOP_NAME_POSE) }

const std::vector<std::string>& converted_fields(const std::string& type) {
  static const std::map<std::string, std::vector<std::string>> tables = {
      {"GloveSample", TELEOP_NAMES(TELEOP_GLOVE_SAMPLE_FIELDS)},
      {"WristPose", TELEOP_NAMES(TELEOP_WRIST_POSE_FIELDS)},
      {"HandCommand", TELEOP_NAMES(TELEOP_HAND_COMMAND_FIELDS)},
      {"ArmCommand", TELEOP_NAMES(TELEOP_ARM_COMMAND_FIELDS)},
      {"HandState", TELEOP_NAMES(TELEOP_HAND_STATE_FIELDS)},
      {"ArmState", TELEOP_NAMES(TELEOP_ARM_STATE_FIELDS)},
      {"CollectPrompt", TELEOP_NAMES(TELEOP_COLLECT_PROMPT_FIELDS)},
  };
  static const std::vector<std::string> none;
  const auto it = tables.find(type);
  return it == tables.end() ? none : it->second;
}

std::vector<std::string> converted_types() {
  return {"GloveSample", "WristPose", "HandCommand", "ArmCommand",
          "HandState",   "ArmState",  "CollectPrompt"};
}

}  // namespace teleop::ros2
