#pragma once
// The ROS 2 mode's conversions between the project's types (idl/teleop.idl) and the
// teleop_msgs wire types (idl/ros2/teleop_msgs.idl, ros2/teleop_msgs/msg/*.msg). Pure
// functions; the DDS layer (teleop/dds/participant.hpp) calls them at the boundary.
//
// The project's Header maps to std_msgs/Header plus three fields after it:
//   stamp_ns        <-> header.stamp (builtin_interfaces/Time: sec = floor(stamp_ns / 1e9),
//                       nanosec = the rest, 0..999999999, also for stamps before the epoch)
//   seq, origin_stamp_ns, source <-> fields of the same names
//   (header.frame_id is written empty and ignored when read)
// Enums are uint8 fields whose values are the .msg constants (the enumerators' values).
// Quaternions: the project's (w, x, y, z) <-> geometry_msgs/Quaternion's (x, y, z, w), by name.
//
// Each topic's fields after the header are listed once, in a table in convert.cpp from which
// both directions are expanded; converted_fields() gives its names, so that a test checks them
// against idl/teleop.idl and idl/ros2/teleop_msgs.idl.
//
// Native -> ROS -> native is lossless for every stamp builtin_interfaces/Time can hold
// (sec within int32: 1901-12-13 to 2038-01-19). Each function returns an empty string on
// success, else what is wrong (a stamp outside that range; from the wire: a nanosec of a
// second or more, an enum value the project does not define), and the output is then unusable.

#include <teleop/idl/ros2/teleop_msgsPubSubTypes.h>
#include <teleop/idl/teleopPubSubTypes.h>

#include <cstdint>
#include <string>
#include <vector>

namespace teleop::ros2 {

namespace rmsg = teleop_msgs::msg::dds_;
using RosTime = builtin_interfaces::msg::dds_::Time_;

/// "rt/" + `topic`: the DDS topic of ROS 2 topic "/" + `topic`.
std::string ros_topic_name(const std::string& topic);

/// stamp_ns -> Time (floor division). Error when the seconds do not fit an int32.
[[nodiscard]] std::string to_ros_time(std::int64_t stamp_ns, RosTime& out);
/// Time -> stamp_ns. Error when nanosec >= 1e9.
[[nodiscard]] std::string from_ros_time(const RosTime& t, std::int64_t& stamp_ns);

[[nodiscard]] std::string to_ros(const GloveSample& in, rmsg::GloveSample_& out);
[[nodiscard]] std::string to_ros(const WristPose& in, rmsg::WristPose_& out);
[[nodiscard]] std::string to_ros(const HandCommand& in, rmsg::HandCommand_& out);
[[nodiscard]] std::string to_ros(const ArmCommand& in, rmsg::ArmCommand_& out);
[[nodiscard]] std::string to_ros(const HandState& in, rmsg::HandState_& out);
[[nodiscard]] std::string to_ros(const ArmState& in, rmsg::ArmState_& out);
[[nodiscard]] std::string to_ros(const CollectPrompt& in, rmsg::CollectPrompt_& out);

[[nodiscard]] std::string from_ros(const rmsg::GloveSample_& in, GloveSample& out);
[[nodiscard]] std::string from_ros(const rmsg::WristPose_& in, WristPose& out);
[[nodiscard]] std::string from_ros(const rmsg::HandCommand_& in, HandCommand& out);
[[nodiscard]] std::string from_ros(const rmsg::ArmCommand_& in, ArmCommand& out);
[[nodiscard]] std::string from_ros(const rmsg::HandState_& in, HandState& out);
[[nodiscard]] std::string from_ros(const rmsg::ArmState_& in, ArmState& out);
[[nodiscard]] std::string from_ros(const rmsg::CollectPrompt_& in, CollectPrompt& out);

/// The topic types converted ("GloveSample", ..., "CollectPrompt": idl/teleop.idl's names).
std::vector<std::string> converted_types();
/// The fields after the header that `type`'s conversions carry, both ways, in the table's
/// order (idl/teleop.idl's); empty for a type not converted.
const std::vector<std::string>& converted_fields(const std::string& type);

/// The ROS 2 wire type of a project type: RosType<HandState>::PubSubType is
/// teleop_msgs::msg::dds_::HandState_PubSubType.
template <typename Native>
struct RosType;
template <>
struct RosType<GloveSample> {
  using PubSubType = rmsg::GloveSample_PubSubType;
};
template <>
struct RosType<WristPose> {
  using PubSubType = rmsg::WristPose_PubSubType;
};
template <>
struct RosType<HandCommand> {
  using PubSubType = rmsg::HandCommand_PubSubType;
};
template <>
struct RosType<ArmCommand> {
  using PubSubType = rmsg::ArmCommand_PubSubType;
};
template <>
struct RosType<HandState> {
  using PubSubType = rmsg::HandState_PubSubType;
};
template <>
struct RosType<ArmState> {
  using PubSubType = rmsg::ArmState_PubSubType;
};
template <>
struct RosType<CollectPrompt> {
  using PubSubType = rmsg::CollectPrompt_PubSubType;
};
template <typename Native>
using RosSample = typename RosType<Native>::PubSubType::type;

}  // namespace teleop::ros2
