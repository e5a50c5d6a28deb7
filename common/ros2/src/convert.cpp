#include "teleop/ros2/convert.hpp"

#include <limits>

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

std::string to_ros(const GloveSample& in, rmsg::GloveSample_& out) {
  if (std::string e = header_to_ros(in.header(), out); !e.empty()) return e;
  out.model(static_cast<std::uint8_t>(in.model()));
  out.values(in.values());
  out.performed(in.performed());
  return {};
}

std::string from_ros(const rmsg::GloveSample_& in, GloveSample& out) {
  if (std::string e = header_from_ros(in, out.header()); !e.empty()) return e;
  if (std::string e = enum_from_ros("model", in.model(), GLOVE_CYBERGLOVE_RAW18, out.model());
      !e.empty()) {
    return e;
  }
  out.values(in.values());
  out.performed(in.performed());
  return {};
}

std::string to_ros(const WristPose& in, rmsg::WristPose_& out) {
  if (std::string e = header_to_ros(in.header(), out); !e.empty()) return e;
  pose_to_ros(in.pose(), out.pose());
  out.deadman(in.deadman());
  return {};
}

std::string from_ros(const rmsg::WristPose_& in, WristPose& out) {
  if (std::string e = header_from_ros(in, out.header()); !e.empty()) return e;
  pose_from_ros(in.pose(), out.pose());
  out.deadman(in.deadman());
  return {};
}

std::string to_ros(const HandCommand& in, rmsg::HandCommand_& out) {
  if (std::string e = header_to_ros(in.header(), out); !e.empty()) return e;
  out.mode(static_cast<std::uint8_t>(in.mode()));
  out.grasp_type(in.grasp_type());
  out.progress(in.progress());
  out.alpha(in.alpha());
  out.joints(in.joints());
  return {};
}

std::string from_ros(const rmsg::HandCommand_& in, HandCommand& out) {
  if (std::string e = header_from_ros(in, out.header()); !e.empty()) return e;
  if (std::string e = enum_from_ros("mode", in.mode(), MODE_DIRECT, out.mode()); !e.empty()) {
    return e;
  }
  out.grasp_type(in.grasp_type());
  out.progress(in.progress());
  out.alpha(in.alpha());
  out.joints(in.joints());
  return {};
}

std::string to_ros(const ArmCommand& in, rmsg::ArmCommand_& out) {
  if (std::string e = header_to_ros(in.header(), out); !e.empty()) return e;
  pose_to_ros(in.target(), out.target());
  out.engaged(in.engaged());
  return {};
}

std::string from_ros(const rmsg::ArmCommand_& in, ArmCommand& out) {
  if (std::string e = header_from_ros(in, out.header()); !e.empty()) return e;
  pose_from_ros(in.target(), out.target());
  out.engaged(in.engaged());
  return {};
}

std::string to_ros(const HandState& in, rmsg::HandState_& out) {
  if (std::string e = header_to_ros(in.header(), out); !e.empty()) return e;
  out.status(static_cast<std::uint8_t>(in.status()));
  out.applied_command_seq(in.applied_command_seq());
  out.joints(in.joints());
  out.command_source(in.command_source());
  out.command_writers(in.command_writers());
  out.speed_limited(in.speed_limited());
  out.rate_dropped(in.rate_dropped());
  return {};
}

std::string from_ros(const rmsg::HandState_& in, HandState& out) {
  if (std::string e = header_from_ros(in, out.header()); !e.empty()) return e;
  if (std::string e = enum_from_ros("status", in.status(), HAND_UNCONFIRMED, out.status());
      !e.empty()) {
    return e;
  }
  out.applied_command_seq(in.applied_command_seq());
  out.joints(in.joints());
  out.command_source(in.command_source());
  out.command_writers(in.command_writers());
  out.speed_limited(in.speed_limited());
  out.rate_dropped(in.rate_dropped());
  return {};
}

std::string to_ros(const ArmState& in, rmsg::ArmState_& out) {
  if (std::string e = header_to_ros(in.header(), out); !e.empty()) return e;
  out.status(static_cast<std::uint8_t>(in.status()));
  out.applied_command_seq(in.applied_command_seq());
  out.joints(in.joints());
  pose_to_ros(in.ee_pose(), out.ee_pose());
  pose_to_ros(in.target(), out.target());
  out.joint_velocities(in.joint_velocities());
  out.manipulability(in.manipulability());
  out.refused_commands(in.refused_commands());
  out.joint_limit_events(in.joint_limit_events());
  out.velocity_limit_events(in.velocity_limit_events());
  out.singularity_events(in.singularity_events());
  out.command_source(in.command_source());
  out.command_writers(in.command_writers());
  return {};
}

std::string from_ros(const rmsg::ArmState_& in, ArmState& out) {
  if (std::string e = header_from_ros(in, out.header()); !e.empty()) return e;
  if (std::string e = enum_from_ros("status", in.status(), ARM_FAULT, out.status()); !e.empty()) {
    return e;
  }
  out.applied_command_seq(in.applied_command_seq());
  out.joints(in.joints());
  pose_from_ros(in.ee_pose(), out.ee_pose());
  pose_from_ros(in.target(), out.target());
  out.joint_velocities(in.joint_velocities());
  out.manipulability(in.manipulability());
  out.refused_commands(in.refused_commands());
  out.joint_limit_events(in.joint_limit_events());
  out.velocity_limit_events(in.velocity_limit_events());
  out.singularity_events(in.singularity_events());
  out.command_source(in.command_source());
  out.command_writers(in.command_writers());
  return {};
}

std::string to_ros(const CollectPrompt& in, rmsg::CollectPrompt_& out) {
  if (std::string e = header_to_ros(in.header(), out); !e.empty()) return e;
  out.step(in.step());
  out.steps(in.steps());
  out.kind(static_cast<std::uint8_t>(in.kind()));
  out.gesture(in.gesture());
  out.level(in.level());
  out.repetition(in.repetition());
  out.phase(static_cast<std::uint8_t>(in.phase()));
  out.phase_s(in.phase_s());
  out.phase_elapsed_s(in.phase_elapsed_s());
  out.motors(in.motors());
  return {};
}

std::string from_ros(const rmsg::CollectPrompt_& in, CollectPrompt& out) {
  if (std::string e = header_from_ros(in, out.header()); !e.empty()) return e;
  out.step(in.step());
  out.steps(in.steps());
  if (std::string e = enum_from_ros("kind", in.kind(), COLLECT_DIRECT, out.kind()); !e.empty()) {
    return e;
  }
  out.gesture(in.gesture());
  out.level(in.level());
  out.repetition(in.repetition());
  if (std::string e = enum_from_ros("phase", in.phase(), COLLECT_DONE, out.phase()); !e.empty()) {
    return e;
  }
  out.phase_s(in.phase_s());
  out.phase_elapsed_s(in.phase_elapsed_s());
  out.motors(in.motors());
  return {};
}

}  // namespace teleop::ros2
