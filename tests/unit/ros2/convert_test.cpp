// The ROS 2 mode's conversions: stamps with floor division, every field of every topic across
// and back, and what a sample from the wire may not hold.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <fstream>
#include <limits>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "teleop/ros2/convert.hpp"

namespace teleop::ros2 {
namespace {

constexpr std::int64_t kS = 1'000'000'000;

Header header(std::int64_t stamp_ns) {
  Header h;
  h.seq(4'000'000'007ULL);
  h.stamp_ns(stamp_ns);
  h.origin_stamp_ns(stamp_ns - 1'234'567);
  h.source("mapper@lab-pc");
  return h;
}

Pose pose(double k) {
  Pose p;
  p.position().x(0.1 * k);
  p.position().y(-0.2 * k);
  p.position().z(0.3 * k);
  p.orientation().w(0.5);
  p.orientation().x(-0.5 * k);
  p.orientation().y(0.25);
  p.orientation().z(-0.125);
  return p;
}

TEST(RosTime, FloorsStampsBeforeAndAfterTheEpoch) {
  struct Case {
    std::int64_t ns;
    std::int32_t sec;
    std::uint32_t nanosec;
  };
  const Case cases[] = {
      {0, 0, 0},
      {1, 0, 1},
      {-1, -1, 999'999'999},
      {kS, 1, 0},
      {-kS, -1, 0},
      {-kS - 1, -2, 999'999'999},
      {1'766'000'000'123'456'789, 1'766'000'000, 123'456'789},
      {static_cast<std::int64_t>(std::numeric_limits<std::int32_t>::max()) * kS + kS - 1,
       std::numeric_limits<std::int32_t>::max(), 999'999'999},
      {static_cast<std::int64_t>(std::numeric_limits<std::int32_t>::min()) * kS,
       std::numeric_limits<std::int32_t>::min(), 0},
  };
  for (const Case& c : cases) {
    RosTime t;
    ASSERT_EQ(to_ros_time(c.ns, t), "") << c.ns;
    EXPECT_EQ(t.sec(), c.sec) << c.ns;
    EXPECT_EQ(t.nanosec(), c.nanosec) << c.ns;
    std::int64_t back = 0;
    ASSERT_EQ(from_ros_time(t, back), "");
    EXPECT_EQ(back, c.ns);
  }
}

TEST(RosTime, RefusesWhatTimeCannotHold) {
  RosTime t;
  const std::int64_t past_2038 =
      (static_cast<std::int64_t>(std::numeric_limits<std::int32_t>::max()) + 1) * kS;
  EXPECT_NE(to_ros_time(past_2038, t).find("outside builtin_interfaces/Time"), std::string::npos);
  EXPECT_NE(to_ros_time(std::numeric_limits<std::int64_t>::min(), t), "");
  EXPECT_NE(
      to_ros_time(static_cast<std::int64_t>(std::numeric_limits<std::int32_t>::min()) * kS - 1, t),
      "");
  t.sec(5);
  t.nanosec(1'000'000'000);
  std::int64_t ns = 0;
  EXPECT_NE(from_ros_time(t, ns).find("nanosec 1000000000"), std::string::npos);
}

template <typename Native>
Native round_trip(const Native& in, RosSample<Native>& ros) {
  EXPECT_EQ(to_ros(in, ros), "");
  Native out;
  EXPECT_EQ(from_ros(ros, out), "");
  return out;
}

void expect_header(const std::int64_t stamp, const auto& ros) {
  EXPECT_EQ(
      static_cast<std::int64_t>(ros.header().stamp().sec()) * kS + ros.header().stamp().nanosec(),
      stamp);
  EXPECT_EQ(ros.header().frame_id(), "");
  EXPECT_EQ(ros.seq(), 4'000'000'007ULL);
  EXPECT_EQ(ros.origin_stamp_ns(), stamp - 1'234'567);
  EXPECT_EQ(std::string(ros.source().c_str()), "mapper@lab-pc");
}

TEST(Convert, GloveSampleRoundTrip) {
  GloveSample in;
  in.header(header(-2'500'000'001));  // before the epoch: floor
  in.model(GLOVE_JOINT_ANGLES20);
  in.values({0.5, -1.25, 3.0});
  in.performed(-1);
  rmsg::GloveSample_ ros;
  const GloveSample out = round_trip(in, ros);
  EXPECT_EQ(ros.header().stamp().sec(), -3);
  EXPECT_EQ(ros.header().stamp().nanosec(), 499'999'999u);
  expect_header(in.header().stamp_ns(), ros);
  EXPECT_EQ(ros.model(), 1);
  EXPECT_EQ(out, in);
}

TEST(Convert, WristPoseRoundTripAndQuaternionByName) {
  WristPose in;
  in.header(header(1'766'000'000'000'000'001));
  in.pose(pose(1.0));
  in.deadman(true);
  rmsg::WristPose_ ros;
  const WristPose out = round_trip(in, ros);
  expect_header(in.header().stamp_ns(), ros);
  EXPECT_EQ(ros.pose().orientation().w(), 0.5);
  EXPECT_EQ(ros.pose().orientation().x(), -0.5);
  EXPECT_EQ(ros.pose().orientation().y(), 0.25);
  EXPECT_EQ(ros.pose().orientation().z(), -0.125);
  EXPECT_EQ(ros.pose().position().y(), -0.2);
  EXPECT_TRUE(ros.deadman());
  EXPECT_EQ(out, in);
}

TEST(Convert, HandCommandRoundTrip) {
  HandCommand in;
  in.header(header(42));
  in.mode(MODE_DIRECT);
  in.grasp_type(7);
  in.progress(0.75);
  in.alpha({0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9});
  in.joints(std::vector<double>(32, 0.01));
  rmsg::HandCommand_ ros;
  const HandCommand out = round_trip(in, ros);
  expect_header(42, ros);
  EXPECT_EQ(ros.mode(), 3);
  EXPECT_EQ(ros.alpha()[8], 0.9);
  EXPECT_EQ(ros.joints().size(), 32u);
  EXPECT_EQ(out, in);
}

TEST(Convert, ArmCommandRoundTrip) {
  ArmCommand in;
  in.header(header(kS));
  in.target(pose(2.0));
  in.engaged(true);
  rmsg::ArmCommand_ ros;
  EXPECT_EQ(round_trip(in, ros), in);
  EXPECT_EQ(ros.target().position().z(), 0.6);
}

TEST(Convert, HandStateRoundTrip) {
  HandState in;
  in.header(header(123'456'789'012));
  in.status(HAND_UNCONFIRMED);
  in.applied_command_seq(99);
  in.joints({0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0, 1.1, 1.2, 1.3});
  in.command_source("mapper@a");
  in.command_writers(2);
  rmsg::HandState_ ros;
  const HandState out = round_trip(in, ros);
  EXPECT_EQ(ros.status(), 6);
  EXPECT_EQ(ros.header().stamp().sec(), 123);
  EXPECT_EQ(ros.header().stamp().nanosec(), 456'789'012u);
  EXPECT_EQ(std::string(ros.command_source().c_str()), "mapper@a");
  EXPECT_EQ(out, in);
}

TEST(Convert, ArmStateRoundTrip) {
  ArmState in;
  in.header(header(-1));
  in.status(ARM_STALE_COMMAND);
  in.applied_command_seq(5);
  in.joints({0.0, -0.7, 0.0, -2.3, 0.0, 1.6, 0.8});
  in.ee_pose(pose(1.0));
  in.target(pose(-1.0));
  in.joint_velocities({0.01, 0.02, 0.03, 0.04, 0.05, 0.06, 0.07});
  in.manipulability(0.087);
  in.refused_commands(1);
  in.joint_limit_events(2);
  in.velocity_limit_events(3);
  in.singularity_events(4);
  in.command_source("mapper@b");
  in.command_writers(1);
  rmsg::ArmState_ ros;
  const ArmState out = round_trip(in, ros);
  EXPECT_EQ(ros.status(), 3);
  EXPECT_EQ(ros.singularity_events(), 4u);
  EXPECT_EQ(ros.target().position().x(), -0.1);
  EXPECT_EQ(out, in);
}

TEST(Convert, CollectPromptRoundTrip) {
  CollectPrompt in;
  in.header(header(7 * kS + 3));
  in.step(17);
  in.steps(400);
  in.kind(COLLECT_DIRECT);
  in.gesture(0);
  in.level(0.4);
  in.repetition(3);
  in.phase(COLLECT_DONE);
  in.phase_s(2.5);
  in.phase_elapsed_s(1.25);
  in.motors(std::vector<double>(12, 0.5));
  rmsg::CollectPrompt_ ros;
  const CollectPrompt out = round_trip(in, ros);
  EXPECT_EQ(ros.kind(), 2);
  EXPECT_EQ(ros.phase(), 6);
  EXPECT_EQ(out, in);
}

TEST(Convert, RefusesEnumValuesAndStampsFromTheWire) {
  rmsg::HandState_ hs;
  hs.status(7);  // one past HAND_UNCONFIRMED
  HandState h;
  EXPECT_NE(from_ros(hs, h).find("status: 7 is none of its constants (0..6)"), std::string::npos);
  rmsg::GloveSample_ gs;
  gs.model(3);  // one past GLOVE_CYBERGLOVE_RAW18
  GloveSample g;
  EXPECT_NE(from_ros(gs, g).find("model: 3 is none of its constants (0..2)"), std::string::npos);
  gs.model(2);
  EXPECT_EQ(from_ros(gs, g).find("model:"), std::string::npos);
  EXPECT_EQ(g.model(), GLOVE_CYBERGLOVE_RAW18);
  rmsg::CollectPrompt_ cp;
  cp.phase(7);
  CollectPrompt c;
  EXPECT_NE(from_ros(cp, c).find("phase: 7"), std::string::npos);
  rmsg::ArmCommand_ ac;
  ac.header().stamp().nanosec(2'000'000'000u);
  ArmCommand a;
  EXPECT_NE(from_ros(ac, a).find("header.stamp: nanosec"), std::string::npos);
}

TEST(Convert, RefusesAStampPast2038) {
  HandState in;
  in.header(header(std::numeric_limits<std::int64_t>::max()));
  rmsg::HandState_ ros;
  EXPECT_NE(to_ros(in, ros).find("header.stamp_ns: "), std::string::npos);
}

TEST(Convert, TopicNames) {
  EXPECT_EQ(ros_topic_name("teleop/hand/state"), "rt/teleop/hand/state");
  EXPECT_EQ(std::string(rmsg::HandState_PubSubType().getName()),
            "teleop_msgs::msg::dds_::HandState_");
}

// The fields of every struct of an IDL file, in order (comments stripped; the subset of IDL
// the project writes: one declaration a ';', no nested braces inside a struct).
std::map<std::string, std::vector<std::string>> idl_structs(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in) << "cannot open " << path;
  std::string text;
  for (std::string line; std::getline(in, line);) {
    text += line.substr(0, line.find("//")) + "\n";
  }
  std::map<std::string, std::vector<std::string>> out;
  const std::regex head(R"(struct\s+([A-Za-z_][A-Za-z0-9_]*)\s*\{)");
  const std::regex name(R"(([A-Za-z_][A-Za-z0-9_]*)\s*(\[\s*\d+\s*\])?\s*$)");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), head);
       it != std::sregex_iterator(); ++it) {
    const auto body_begin = static_cast<std::size_t>(it->position(0) + it->length(0));
    const std::size_t body_end = text.find('}', body_begin);
    std::vector<std::string>& fields = out[(*it)[1]];
    std::stringstream body(text.substr(body_begin, body_end - body_begin));
    for (std::string decl; std::getline(body, decl, ';');) {
      std::smatch m;
      if (std::regex_search(decl, m, name)) fields.push_back(m[1]);
    }
  }
  return out;
}

std::vector<std::string> without(std::vector<std::string> fields,
                                 const std::vector<std::string>& leading) {
  for (const std::string& f : leading) {
    if (!fields.empty() && fields.front() == f) fields.erase(fields.begin());
  }
  return fields;
}

// Both directions are expanded from one table per type; this checks each table against the
// IDL, so a field added to idl/teleop.idl (and, as check_interfaces.py demands, to the ROS
// types) and not to the table fails here, naming the type.
TEST(ConvertTables, CarryEveryFieldOfEveryTopicTypeOfTheIdl) {
  const auto native = idl_structs(TELEOP_SOURCE_DIR "/idl/teleop.idl");
  ASSERT_FALSE(native.empty());
  std::vector<std::string> topic_types;
  for (const auto& [type, fields] : native) {
    if (!fields.empty() && fields.front() == "header") topic_types.push_back(type);
  }
  std::vector<std::string> converted = converted_types();
  std::sort(converted.begin(), converted.end());
  EXPECT_EQ(converted, topic_types) << "every struct with a header in idl/teleop.idl is a topic";
  for (const std::string& type : topic_types) {
    EXPECT_EQ(converted_fields(type), without(native.at(type), {"header"}))
        << type << ": the table in common/ros2/src/convert.cpp differs from idl/teleop.idl";
  }
}

TEST(ConvertTables, CarryEveryFieldOfTheRosWireTypes) {
  const auto ros = idl_structs(TELEOP_SOURCE_DIR "/idl/ros2/teleop_msgs.idl");
  for (const std::string& type : converted_types()) {
    ASSERT_EQ(ros.count(type + "_"), 1U) << type << "_ missing from idl/ros2/teleop_msgs.idl";
    EXPECT_EQ(converted_fields(type),
              without(ros.at(type + "_"), {"header", "seq", "origin_stamp_ns", "source"}))
        << type << ": the table in common/ros2/src/convert.cpp differs from teleop_msgs.idl";
  }
  EXPECT_TRUE(converted_fields("NoSuchType").empty());
}

}  // namespace
}  // namespace teleop::ros2
