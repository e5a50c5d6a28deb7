// The ROS 2 mode as a ROS 2 node's Cyclone DDS middleware sees it: teleop-test-cyclone-peer
// (Cyclone DDS, types compiled by idlc from the .msg files, no project code) subscribes to
// every rt/teleop/... topic with the default ROS 2 QoS.
//  1. The project's writers in the ROS 2 mode publish a known sample on each of the seven
//     topics: the reader receives each, every field of the ROS form as expected.
//  2. The real components in the ROS 2 mode run the pipeline: the reader receives the six
//     pipeline topics, with stamps, sequence numbers and origin stamps that agree.
//  3. The other way: glove samples that teleop-test-cyclone-peer publishes as a ROS 2 node
//     would reach the project's reader, every field as sent, and one with an undefined
//     model is dropped and counted; a publisher with ROS 2's default QoS does not match.

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "support/process.hpp"
#include "teleop/core/time.hpp"
#include "teleop/dds/participant.hpp"

namespace teleop::testing {
namespace {

using namespace std::chrono_literals;
using Fields = std::map<std::string, std::string>;

/// One line of the reader: its topic and its fields.
struct Line {
  std::string topic;
  Fields fields;
};

std::vector<Line> parse(const std::string& out) {
  std::vector<Line> lines;
  for (const std::string& text : lines_of(out)) {
    if (text == "ready") continue;
    std::istringstream in(text);
    Line line;
    in >> line.topic;
    std::string token;
    while (in >> token) {
      const auto eq = token.find('=');
      if (eq == std::string::npos) continue;
      line.fields[token.substr(0, eq)] = token.substr(eq + 1);
    }
    lines.push_back(std::move(line));
  }
  return lines;
}

std::string num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string list(const std::vector<double>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? "," : "") + num(v[i]);
  return s;
}

std::string quoted(const std::string& s) { return "\"" + s + "\""; }

/// What a ROS 2 subscriber must see of the project's header: std_msgs/Header (stamp floored
/// to s + ns) and seq, origin_stamp_ns, source after it.
void expect_header(Fields& e, const Header& h) {
  const std::int64_t s = h.stamp_ns() >= 0 ? h.stamp_ns() / 1'000'000'000
                                           : -((-h.stamp_ns() + 999'999'999) / 1'000'000'000);
  e["header.stamp.sec"] = std::to_string(s);
  e["header.stamp.nanosec"] = std::to_string(h.stamp_ns() - s * 1'000'000'000);
  e["header.frame_id"] = "\"\"";
  e["seq"] = std::to_string(h.seq());
  e["origin_stamp_ns"] = std::to_string(h.origin_stamp_ns());
  e["source"] = quoted(h.source().c_str());
}

void expect_pose(Fields& e, const std::string& name, const Pose& p) {
  e[name + ".position"] =
      num(p.position().x()) + "," + num(p.position().y()) + "," + num(p.position().z());
  // geometry_msgs/Quaternion is x, y, z, w.
  e[name + ".orientation.xyzw"] = num(p.orientation().x()) + "," + num(p.orientation().y()) + "," +
                                  num(p.orientation().z()) + "," + num(p.orientation().w());
}

Header header(std::uint64_t seq, std::int64_t stamp, const char* source) {
  Header h;
  h.seq(seq);
  h.stamp_ns(stamp);
  h.origin_stamp_ns(stamp - 2'000'001);
  h.source(source);
  return h;
}

Pose pose(double a) {
  Pose p;
  p.position().x(0.25 + a);
  p.position().y(-0.125);
  p.position().z(1.0 / 3.0);
  p.orientation().w(std::sqrt(0.5));
  p.orientation().x(0.0);
  p.orientation().y(-std::sqrt(0.5));
  p.orientation().z(1e-9);
  return p;
}

/// The reader's lines of `topic`.
std::vector<Fields> of(const std::vector<Line>& lines, const std::string& topic) {
  std::vector<Fields> out;
  for (const Line& l : lines) {
    if (l.topic == topic) out.push_back(l.fields);
  }
  return out;
}

void expect_received(const std::vector<Line>& lines, const std::string& topic,
                     const Fields& expected) {
  const std::vector<Fields> got = of(lines, topic);
  ASSERT_FALSE(got.empty()) << topic << ": the Cyclone DDS reader received nothing";
  for (const Fields& f : got) {
    EXPECT_EQ(f.size(), expected.size()) << topic << ": fields received";
    for (const auto& [name, value] : expected) {
      const auto it = f.find(name);
      ASSERT_NE(it, f.end()) << topic << ": no field " << name;
      EXPECT_EQ(it->second, value) << topic << ": field " << name;
    }
  }
}

class CycloneTest : public ::testing::Test {
 protected:
  std::string qos = source_dir() + "/config/qos/ros2.xml";
};

TEST_F(CycloneTest, ProjectWritersReachCycloneWithEveryFieldOnEveryTopic) {
  TestDomain domain;
  dds::Participant participant({domain.id(), qos, "ros2-cyclone-test"});
  ASSERT_TRUE(participant.ros2()) << "config/qos/ros2.xml's teleop.ros2 property";
  Process reader(TELEOP_CYCLONE_PEER, {"--domain", domain.str()});

  // Stamps on both sides of a second and of the epoch, every enum at a value of its own.
  const std::int64_t now = realtime_ns();
  GloveSample glove;
  glove.header(header(11, now, "glove@test"));
  glove.model(GLOVE_JOINT_ANGLES20);
  glove.values({0.1, -0.2, 1e-300, 3.5});
  glove.performed(-1);
  WristPose wrist;
  wrist.header(header(12, -1'500'000'000, "tracker@test"));
  wrist.pose(pose(0.5));
  wrist.deadman(true);
  HandCommand hand_command;
  hand_command.header(header(13, now + 999'999'999, "mapper@test"));
  hand_command.mode(MODE_GESTURE);
  hand_command.grasp_type(3);
  hand_command.progress(0.625);
  hand_command.alpha({0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.875});
  hand_command.joints({0.0, 0.5, 1.0, 0.25, 0.75, 0.1, 0.2, 0.3, 0.4, 0.6, 0.7, 0.8});
  ArmCommand arm_command;
  arm_command.header(header(14, now, "mapper@test"));
  arm_command.target(pose(-0.5));
  arm_command.engaged(true);
  HandState hand_state;
  hand_state.header(header(15, now, "hand-server@test"));
  hand_state.status(HAND_SAFE_POSE);
  hand_state.applied_command_seq(13);
  hand_state.joints(
      {0.0, -0.2618, 0.0, 0.0, -0.2618, 0.0, 0.0, -0.2618, 0.0, 0.0, -0.2618, 0.0, 1.5});
  hand_state.command_source("mapper@test");
  hand_state.command_writers(2);
  ArmState arm_state;
  arm_state.header(header(16, 0, "arm-server@test"));
  arm_state.status(ARM_HOLDING);
  arm_state.applied_command_seq(14);
  arm_state.joints({0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785});
  arm_state.ee_pose(pose(0.0));
  arm_state.target(pose(0.125));
  arm_state.joint_velocities({0.01, -0.02, 0.0, 0.0, 0.0, 0.0, 0.5});
  arm_state.manipulability(0.0870123);
  arm_state.refused_commands(1);
  arm_state.joint_limit_events(2);
  arm_state.velocity_limit_events(3);
  arm_state.singularity_events(4);
  arm_state.command_source("mapper@test");
  arm_state.command_writers(1);
  CollectPrompt prompt;
  prompt.header(header(17, now, "collect@test"));
  prompt.step(41);
  prompt.steps(430);
  prompt.kind(COLLECT_PROGRESS);
  prompt.gesture(2);
  prompt.level(0.6);
  prompt.repetition(7);
  prompt.phase(COLLECT_SETTLE);
  prompt.phase_s(1.5);
  prompt.phase_elapsed_s(0.25);
  prompt.motors({});

  dds::Writer<GloveSamplePubSubType> w_glove(participant, dds::kGlove);
  dds::Writer<WristPosePubSubType> w_wrist(participant, dds::kWrist);
  dds::Writer<HandCommandPubSubType> w_hand_command(participant, dds::kHandCommand);
  dds::Writer<ArmCommandPubSubType> w_arm_command(participant, dds::kArmCommand);
  dds::Writer<HandStatePubSubType> w_hand_state(participant, dds::kHandState);
  dds::Writer<ArmStatePubSubType> w_arm_state(participant, dds::kArmState);
  dds::Writer<CollectPromptPubSubType> w_prompt(participant, dds::kCollectPrompt);
  ASSERT_TRUE(eventually(
      [&] {
        return w_glove.matched() >= 1 && w_wrist.matched() >= 1 && w_hand_command.matched() >= 1 &&
               w_arm_command.matched() >= 1 && w_hand_state.matched() >= 1 &&
               w_arm_state.matched() >= 1 && w_prompt.matched() >= 1;
      },
      15s))
      << "the Cyclone DDS reader did not match every writer: " << reader.stderr_text();
  const std::set<std::string> topics{"rt/teleop/glove",         "rt/teleop/wrist",
                                     "rt/teleop/hand/command",  "rt/teleop/arm/command",
                                     "rt/teleop/hand/state",    "rt/teleop/arm/state",
                                     "rt/teleop/collect/prompt"};
  // Volatile, as ROS 2's default: what is written before the reader's own side of the match
  // is not delivered, so the same samples go out every 20 ms until it holds 3 of each.
  const auto received_all = [&] {
    std::map<std::string, int> count;
    for (const Line& l : parse(reader.stdout_text())) ++count[l.topic];
    for (const std::string& t : topics) {
      if (count[t] < 3) return false;
    }
    return true;
  };
  bool all = false;
  for (int i = 0; i < 500 && !all; ++i) {  // 10 s
    EXPECT_TRUE(w_glove.write(glove));
    EXPECT_TRUE(w_wrist.write(wrist));
    EXPECT_TRUE(w_hand_command.write(hand_command));
    EXPECT_TRUE(w_arm_command.write(arm_command));
    EXPECT_TRUE(w_hand_state.write(hand_state));
    EXPECT_TRUE(w_arm_state.write(arm_state));
    EXPECT_TRUE(w_prompt.write(prompt));
    std::this_thread::sleep_for(20ms);  // not a wait: the resend period, until all arrived
    all = received_all();
  }
  EXPECT_TRUE(all) << "the reader did not receive 3 samples of every topic in 10 s";
  EXPECT_EQ(reader.stop(5s), 0) << reader.stderr_text();
  const std::vector<Line> lines = parse(reader.stdout_text());
  for (const Line& l : lines) EXPECT_TRUE(topics.count(l.topic)) << l.topic;

  Fields e;
  expect_header(e, glove.header());
  e["model"] = "1";
  e["values"] = list(glove.values());
  e["performed"] = "-1";
  expect_received(lines, "rt/teleop/glove", e);
  e.clear();
  expect_header(e, wrist.header());
  EXPECT_EQ(e["header.stamp.sec"], "-2");  // floor, not truncation
  EXPECT_EQ(e["header.stamp.nanosec"], "500000000");
  expect_pose(e, "pose", wrist.pose());
  e["deadman"] = "1";
  expect_received(lines, "rt/teleop/wrist", e);
  e.clear();
  expect_header(e, hand_command.header());
  e["mode"] = "2";
  e["grasp_type"] = "3";
  e["progress"] = num(0.625);
  e["alpha"] = list({hand_command.alpha().begin(), hand_command.alpha().end()});
  e["joints"] = list(hand_command.joints());
  expect_received(lines, "rt/teleop/hand/command", e);
  e.clear();
  expect_header(e, arm_command.header());
  expect_pose(e, "target", arm_command.target());
  e["engaged"] = "1";
  expect_received(lines, "rt/teleop/arm/command", e);
  e.clear();
  expect_header(e, hand_state.header());
  e["status"] = "3";
  e["applied_command_seq"] = "13";
  e["joints"] = list(hand_state.joints());
  e["command_source"] = "\"mapper@test\"";
  e["command_writers"] = "2";
  expect_received(lines, "rt/teleop/hand/state", e);
  e.clear();
  expect_header(e, arm_state.header());
  e["status"] = "2";
  e["applied_command_seq"] = "14";
  e["joints"] = list(arm_state.joints());
  expect_pose(e, "ee_pose", arm_state.ee_pose());
  expect_pose(e, "target", arm_state.target());
  e["joint_velocities"] = list(arm_state.joint_velocities());
  e["manipulability"] = num(0.0870123);
  e["refused_commands"] = "1";
  e["joint_limit_events"] = "2";
  e["velocity_limit_events"] = "3";
  e["singularity_events"] = "4";
  e["command_source"] = "\"mapper@test\"";
  e["command_writers"] = "1";
  expect_received(lines, "rt/teleop/arm/state", e);
  e.clear();
  expect_header(e, prompt.header());
  e["step"] = "41";
  e["steps"] = "430";
  e["kind"] = "1";
  e["gesture"] = "2";
  e["level"] = num(0.6);
  e["repetition"] = "7";
  e["phase"] = "2";
  e["phase_s"] = num(1.5);
  e["phase_elapsed_s"] = num(0.25);
  e["motors"] = "";
  expect_received(lines, "rt/teleop/collect/prompt", e);
}

TEST_F(CycloneTest, RealComponentsInTheRos2ModeReachCyclone) {
  TestDomain domain;
  const auto with = [&](std::vector<std::string> extra) {
    for (const char* a : {"--domain", "", "--qos", ""}) extra.emplace_back(a);
    extra[extra.size() - 3] = domain.str();
    extra.back() = qos;
    return extra;
  };
  Process reader(TELEOP_CYCLONE_PEER, {"--domain", domain.str()});
  Process sim("teleop-hand-sim", with({}));
  Process hand_server("teleop-hand-server", with({}));
  Process arm_server("teleop-arm-server", with({}));
  Process mapper("teleop-mapper", with({}));
  // The servers' states reach the reader: the components are up and matched.
  ASSERT_TRUE(eventually(
      [&] {
        const std::vector<Line> l = parse(reader.stdout_text());
        return !of(l, "rt/teleop/hand/state").empty() && !of(l, "rt/teleop/arm/state").empty();
      },
      15s))
      << reader.stderr_text() << hand_server.stderr_text();
  // The latest state of each server, as the reader received it: field -> value.
  const auto latest = [&](const char* topic) {
    const std::vector<Fields> got = of(parse(reader.stdout_text()), topic);
    return got.empty() ? Fields{} : got.back();
  };
  const auto field = [](const Fields& f, const char* key) {
    const auto it = f.find(key);
    return it == f.end() ? std::string() : it->second;
  };
  // Both servers count the mapper's command writer.
  ASSERT_TRUE(wait_until(
      [&] {
        const std::string h = field(latest("rt/teleop/hand/state"), "command_writers");
        const std::string a = field(latest("rt/teleop/arm/state"), "command_writers");
        return !h.empty() && h != "0" && !a.empty() && a != "0";
      },
      15s, "both servers' states counting the mapper's command writer"))
      << mapper.stderr_text();
  Process glove("teleop-glove", with({"--rate", "100", "--duration", "3"}));
  Process tracker("teleop-tracker", with({"--rate", "100", "--duration", "3"}));
  EXPECT_EQ(glove.wait(15s), 0) << glove.stderr_text();
  EXPECT_EQ(tracker.wait(15s), 0) << tracker.stderr_text();
  // The operator's samples went through once both servers are stale (HAND_STALE_COMMAND 2, or
  // already HAND_SAFE_POSE 3; ARM_STALE_COMMAND 3): their commands stopped coming.
  EXPECT_TRUE(wait_until(
      [&] {
        const std::string hand = field(latest("rt/teleop/hand/state"), "status");
        return (hand == "2" || hand == "3") &&
               field(latest("rt/teleop/arm/state"), "status") == "3";
      },
      5s, "both servers' states stale after the operator's last samples"));
  EXPECT_EQ(mapper.stop(3s), 0) << mapper.stderr_text();
  EXPECT_EQ(hand_server.stop(3s), 0) << hand_server.stderr_text();
  EXPECT_EQ(arm_server.stop(3s), 0) << arm_server.stderr_text();
  EXPECT_EQ(sim.stop(3s), 0) << sim.stderr_text();
  EXPECT_EQ(reader.stop(5s), 0) << reader.stderr_text();
  EXPECT_NE(mapper.stderr_text().find("ROS 2 mode"), std::string::npos);
  const std::vector<Line> lines = parse(reader.stdout_text());

  const std::int64_t now_s = realtime_ns() / 1'000'000'000;
  for (const char* topic :
       {"rt/teleop/glove", "rt/teleop/wrist", "rt/teleop/hand/command", "rt/teleop/arm/command",
        "rt/teleop/hand/state", "rt/teleop/arm/state"}) {
    const std::vector<Fields> got = of(lines, topic);
    // 300 samples at 100 Hz; discovery may cost the first second on a loaded machine.
    EXPECT_GE(got.size(), 100u) << topic;
    for (const Fields& f : got) {
      ASSERT_TRUE(f.count("header.stamp.sec") && f.count("header.stamp.nanosec")) << topic;
      EXPECT_LE(std::abs(std::stoll(f.at("header.stamp.sec")) - now_s), 60) << topic;
      EXPECT_LT(std::stoull(f.at("header.stamp.nanosec")), 1'000'000'000ull) << topic;
    }
  }
  // Sequence numbers and origin stamps travel: the hand state names a command the reader
  // also received, with that command's origin stamp, which is a glove sample's stamp.
  std::set<std::int64_t> glove_stamps;
  for (const Fields& f : of(lines, "rt/teleop/glove")) {
    glove_stamps.insert(std::stoll(f.at("header.stamp.sec")) * 1'000'000'000 +
                        std::stoll(f.at("header.stamp.nanosec")));
    EXPECT_EQ(f.at("model"), "0") << "the synthetic glove is a CyberGlove";
    EXPECT_EQ(std::count(f.at("values").begin(), f.at("values").end(), ','), 21);
  }
  // (The reader keeps the last 10 samples, as ROS 2's default: on a loaded machine it may
  // miss some, so what is checked is that what it received agrees, not that it is complete.)
  ASSERT_FALSE(glove_stamps.empty());
  std::map<std::string, std::string> command_origin;  // seq -> origin_stamp_ns
  std::size_t from_glove = 0;
  for (const Fields& f : of(lines, "rt/teleop/hand/command")) {
    command_origin[f.at("seq")] = f.at("origin_stamp_ns");
    const std::int64_t origin = std::stoll(f.at("origin_stamp_ns"));
    if (glove_stamps.count(origin)) ++from_glove;
  }
  EXPECT_GE(from_glove, 100u) << "hand commands whose origin is a glove sample the reader received";
  std::size_t ok = 0, traced = 0;
  for (const Fields& f : of(lines, "rt/teleop/hand/state")) {
    EXPECT_EQ(std::count(f.at("joints").begin(), f.at("joints").end(), ','), 12);
    if (f.at("status") == "1") ++ok;  // HAND_OK
    const auto it = command_origin.find(f.at("applied_command_seq"));
    // (applied_command_seq 0 with origin 0: nothing applied yet, not the command of seq 0)
    if (it != command_origin.end() && f.at("origin_stamp_ns") != "0") {
      ++traced;
      EXPECT_EQ(f.at("origin_stamp_ns"), it->second);
    }
  }
  EXPECT_GE(ok, 100u) << "hand states with status HAND_OK";
  EXPECT_GE(traced, 100u) << "hand states naming a command the reader received";
  std::map<std::string, std::string> arm_origin;
  for (const Fields& f : of(lines, "rt/teleop/arm/command")) {
    arm_origin[f.at("seq")] = f.at("origin_stamp_ns");
  }
  std::size_t arm_traced = 0;
  for (const Fields& f : of(lines, "rt/teleop/arm/state")) {
    EXPECT_LE(std::stoi(f.at("status")), 4);
    const auto it = arm_origin.find(f.at("applied_command_seq"));
    if (it != arm_origin.end() && f.at("origin_stamp_ns") != "0") {
      ++arm_traced;
      EXPECT_EQ(f.at("origin_stamp_ns"), it->second);
    }
  }
  EXPECT_GE(arm_traced, 100u) << "arm states naming a command the reader received";
}

TEST_F(CycloneTest, GloveSamplesFromCycloneReachTheProjectsReader) {
  TestDomain domain;
  dds::Participant participant({domain.id(), qos, "ros2-cyclone-test"});
  std::mutex mutex;
  std::vector<GloveSample> received;
  dds::Reader<GloveSamplePubSubType> reader(participant, dds::kGlove,
                                            [&](const GloveSample& s, const dds::SampleMeta&) {
                                              const std::lock_guard lock(mutex);
                                              received.push_back(s);
                                            });
  constexpr int kSent = 50;  // the last with model 9, which no constant names
  Process peer(TELEOP_CYCLONE_PEER,
               {"--domain", domain.str(), "--publish-glove", std::to_string(kSent)});
  ASSERT_EQ(peer.wait(20s), 0) << peer.stdout_text() << peer.stderr_text();
  EXPECT_TRUE(eventually([&] { return reader.rejected() >= 1; }, 5s));
  EXPECT_EQ(reader.rejected(), 1u) << "the sample of model 9";

  std::map<std::uint64_t, Fields> sent;
  for (const Line& l : parse(peer.stdout_text())) {
    if (l.topic == "sent") sent[std::stoull(l.fields.at("seq"))] = l.fields;
  }
  ASSERT_EQ(sent.size(), static_cast<std::size_t>(kSent));
  const std::lock_guard lock(mutex);
  // Volatile: what was sent before the project's side of the match is not delivered.
  EXPECT_GE(received.size(), static_cast<std::size_t>(kSent) - 10);
  for (const GloveSample& g : received) {
    ASSERT_TRUE(sent.count(g.header().seq())) << g.header().seq();
    EXPECT_NE(g.header().seq(), static_cast<std::uint64_t>(kSent - 1)) << "model 9 delivered";
    Fields e;
    expect_header(e, g.header());
    e["header.frame_id"] = "\"glove_frame\"";  // not carried: the project's header has none
    e["model"] = std::to_string(static_cast<int>(g.model()));
    e["values"] = list(g.values());
    e["performed"] = std::to_string(g.performed());
    EXPECT_EQ(e, sent.at(g.header().seq())) << "glove sample " << g.header().seq();
  }
}

TEST_F(CycloneTest, APublisherWithRos2DefaultQosDoesNotMatchTheProjectsReader) {
  // The project's readers request a deadline and a liveliness lease, which ROS 2's default
  // publisher QoS does not offer (docs/ros2.md).
  TestDomain domain;
  dds::Participant participant({domain.id(), qos, "ros2-cyclone-test"});
  std::atomic<int> received{0};
  dds::Reader<GloveSamplePubSubType> reader(
      participant, dds::kGlove, [&](const GloveSample&, const dds::SampleMeta&) { ++received; });
  Process peer(TELEOP_CYCLONE_PEER,
               {"--domain", domain.str(), "--publish-glove", "5", "--ros-default-qos"});
  EXPECT_EQ(peer.wait(20s), 3) << peer.stdout_text() << peer.stderr_text();
  EXPECT_EQ(peer.stdout_text(), "no reader matched\n");
  EXPECT_EQ(reader.matched(), 0);
  EXPECT_EQ(received.load(), 0);
}

}  // namespace
}  // namespace teleop::testing
