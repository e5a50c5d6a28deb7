// Two command sources on one domain (docs/qos.md, "Ownership"): two teleop-mapper with different
// mappings drive the hand server and the arm server from one glove and one tracker. The
// servers must obey one of them only (HandState / ArmState command_source constant, the other
// reported: command_writers 2 and a log line), hand over to the other when the owner is killed
// (SIGKILL: the command readers' 100 ms deadline plus the 50 ms a new writer must be alone,
// bounded here generously), and hand over to a stronger writer (a third mapper whose QoS file
// gives strength 200) when it starts.
// Everything real: executables, Fast DDS on loopback, the compiled-in default QoS
// (TELEOP_OWNERSHIP_QOS=FILE runs it on another QoS file).

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <mutex>
#include <optional>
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

/// The command_source and command_writers of every state one server published, in order.
class SourceLog {
 public:
  struct Entry {
    std::int64_t t_ns;  // CLOCK_MONOTONIC at reception
    std::string source;
    std::uint32_t writers;
  };
  void add(const std::string& source, std::uint32_t writers) {
    const std::lock_guard lock(mutex_);
    entries_.push_back({monotonic_ns(), source, writers});
  }
  std::vector<Entry> since(std::int64_t t_ns) const {
    const std::lock_guard lock(mutex_);
    std::vector<Entry> out;
    for (const Entry& e : entries_) {
      if (e.t_ns >= t_ns) out.push_back(e);
    }
    return out;
  }
  std::optional<Entry> last() const {
    const std::lock_guard lock(mutex_);
    if (entries_.empty()) return std::nullopt;
    return entries_.back();
  }
  std::string last_source() const {
    const auto e = last();
    return e ? e->source : std::string();
  }

 private:
  mutable std::mutex mutex_;
  std::vector<Entry> entries_;
};

/// The distinct sources in order of change ("a b a b ..."), for failure messages.
std::string changes(const std::vector<SourceLog::Entry>& entries, std::size_t* count) {
  std::string out;
  std::string prev;
  *count = 0;
  for (const auto& e : entries) {
    if (e.source == prev) continue;
    if (!prev.empty()) ++*count;
    if (*count < 20) out += (out.empty() ? "" : " -> ") + e.source;
    prev = e.source;
  }
  return out;
}

/// The QoS file under test: the compiled-in default (""), or the file TELEOP_OWNERSHIP_QOS
/// names (e.g. a file without ownership, to see this test fail).
std::string qos_under_test() {
  const char* env = std::getenv("TELEOP_OWNERSHIP_QOS");
  return env != nullptr ? env : "";
}

/// The QoS file under test with the command writers' ownership strength 100 -> `strength`: how
/// a lab makes a supervisor's (higher) or a backup mapper's (lower) QoS file.
std::string qos_with_strength(int strength) {
  const std::string base = qos_under_test();
  std::ifstream in(base.empty() ? source_dir() + "/config/qos/default.xml" : base);
  std::stringstream buf;
  buf << in.rdbuf();
  std::string xml = buf.str();
  const std::string from = "<ownershipStrength><value>100</value></ownershipStrength>";
  const std::string to =
      "<ownershipStrength><value>" + std::to_string(strength) + "</value></ownershipStrength>";
  int replaced = 0;
  for (auto pos = xml.find(from); pos != std::string::npos; pos = xml.find(from, pos)) {
    xml.replace(pos, from.size(), to);
    ++replaced;
  }
  EXPECT_EQ(replaced, 2) << "default.xml should give both command writers strength 100";
  const std::string path = temp_path("strength_" + std::to_string(strength) + ".xml");
  std::ofstream(path) << xml;
  return path;
}

/// Every entry's source is `source` (and at least `min` entries).
::testing::AssertionResult all_from(const std::vector<SourceLog::Entry>& entries,
                                    const std::string& source, std::size_t min) {
  if (entries.size() < min) {
    return ::testing::AssertionFailure() << "only " << entries.size() << " states";
  }
  std::size_t n = 0;
  for (const auto& e : entries) {
    if (e.source != source) {
      return ::testing::AssertionFailure()
             << "a state applied commands of " << e.source << ", not " << source
             << "; sources in order: " << changes(entries, &n);
    }
  }
  return ::testing::AssertionSuccess();
}

TEST(Ownership, ServersObeyOneMapperHandOverWhenItDiesAndToAStrongerOne) {
  TestDomain domain;
  const std::string qos = qos_under_test();
  std::vector<std::string> common{"--domain", domain.str()};
  if (!qos.empty()) common.insert(common.end(), {"--qos", qos});
  const auto with = [&](std::vector<std::string> extra) {
    extra.insert(extra.end(), common.begin(), common.end());
    return extra;
  };
  const std::string strong_qos = qos_with_strength(200);

  dds::Participant participant({domain.id(), qos, "ownership-test"});
  SourceLog hand, arm;
  dds::Reader<HandStatePubSubType> hand_reader(
      participant, dds::kHandState, [&](const HandState& s, const dds::SampleMeta&) {
        hand.add(s.command_source().to_string(), s.command_writers());
      });
  dds::Reader<ArmStatePubSubType> arm_reader(
      participant, dds::kArmState, [&](const ArmState& s, const dds::SampleMeta&) {
        arm.add(s.command_source().to_string(), s.command_writers());
      });

  Process sim("teleop-hand-sim", with({}));
  Process hand_server("teleop-hand-server", with({}));
  Process arm_server("teleop-arm-server", with({}));
  std::optional<Process> hybrid, joint, supervisor;
  hybrid.emplace("teleop-mapper", with({"--mapping", "hybrid", "--name", "mapper-hybrid"}));
  joint.emplace("teleop-mapper", with({"--mapping", "joint", "--name", "mapper-joint"}));
  ASSERT_TRUE(
      eventually([&] { return hand_reader.matched() >= 1 && arm_reader.matched() >= 1; }, 10s))
      << "the servers' state writers never matched";
  Process glove("teleop-glove", with({"--rate", "100", "--duration", "60"}));
  Process tracker("teleop-tracker", with({"--duration", "60"}));

  // 1. Both mappers matched and commanding: each server follows one and reports the other.
  const auto both_matched = [](const SourceLog& log) {
    const auto e = log.last();
    return e && e->writers == 2 && !e->source.empty();
  };
  ASSERT_TRUE(eventually([&] { return both_matched(hand) && both_matched(arm); }, 15s))
      << "the servers never reported two command writers; hand: " << hand.last_source()
      << ", arm: " << arm.last_source() << "\n"
      << hand_server.stderr_text();
  // Equal strengths: the lowest GUID owns (the DDS rule), and may take over from the first
  // writer heard once its own first sample arrives: the start-up has settled once 50 states
  // of each server in a row follow one mapper.
  const auto settled = [](const SourceLog& log, std::int64_t from) {
    const auto e = log.since(from);
    if (e.size() < 50) return false;
    for (std::size_t i = e.size() - 50; i < e.size(); ++i) {
      if (e[i].source.empty() || e[i].source != e.back().source) return false;
    }
    return true;
  };
  const std::int64_t matched = monotonic_ns();
  ASSERT_TRUE(wait_until([&] { return settled(hand, matched) && settled(arm, matched); }, 10s,
                         "50 states of each server in a row following one mapper"))
      << "hand follows " << hand.last_source() << ", arm " << arm.last_source();
  const std::int64_t window1 = monotonic_ns();
  std::this_thread::sleep_for(2500ms);  // not a wait: 2.5 s in which no server may change owner
  const std::string hand_owner = hand.last_source();
  const std::string arm_owner = arm.last_source();
  ASSERT_TRUE(hand_owner == "mapper-hybrid" || hand_owner == "mapper-joint") << hand_owner;
  ASSERT_TRUE(arm_owner == "mapper-hybrid" || arm_owner == "mapper-joint") << arm_owner;
  EXPECT_TRUE(all_from(hand.since(window1), hand_owner, 20)) << "hand server";
  EXPECT_TRUE(all_from(arm.since(window1), arm_owner, 20)) << "arm server";
  for (const auto& e : hand.since(window1)) ASSERT_EQ(e.writers, 2u);
  for (const auto& e : arm.since(window1)) ASSERT_EQ(e.writers, 2u);
  // The servers said so in their logs: whom they follow and whom they ignore.
  EXPECT_NE(hand_server.stderr_text().find("teleop/hand/command: 2 writers matched"),
            std::string::npos)
      << hand_server.stderr_text();
  EXPECT_NE(arm_server.stderr_text().find("teleop/arm/command: 2 writers matched"),
            std::string::npos)
      << arm_server.stderr_text();

  // 2. SIGKILL the hand's owner: the other mapper takes over (its samples arrive, the dead
  // one's deadline passes: 100 ms), and nothing flips back.
  std::optional<Process>& owner = hand_owner == "mapper-hybrid" ? hybrid : joint;
  const std::string other = hand_owner == "mapper-hybrid" ? "mapper-joint" : "mapper-hybrid";
  const std::int64_t killed = monotonic_ns();
  owner->stop(2s, SIGKILL);
  std::optional<Process>& survivor = hand_owner == "mapper-hybrid" ? joint : hybrid;
  const bool handed_over =
      eventually([&] { return hand.last_source() == other && arm.last_source() == other; }, 2s);
  const std::int64_t handed_over_ns = monotonic_ns();
  // Fast DDS 2.9.1's shared-memory transport may leave a mutex locked by the killed process
  // (the shipped files use UDPv4 alone for that, docs/qos.md; TELEOP_OWNERSHIP_QOS may not): a
  // survivor that then aborts is a defect of its own, named as such.
  ASSERT_TRUE(survivor->running())
      << "the surviving mapper died after " << hand_owner << " was killed:\n"
      << survivor->stderr_text();
  ASSERT_TRUE(handed_over) << "no hand-over to " << other << " within 2 s of killing " << hand_owner
                           << "; hand follows " << hand.last_source() << ", arm "
                           << arm.last_source();
  std::printf("hand-over after SIGKILL of the owner: %.0f ms (100 ms deadline + 50 ms alone)\n",
              static_cast<double>(handed_over_ns - killed) * 1e-6);
  // States arrive in order: from the hand-over on, every one must follow the survivor.
  const std::int64_t window2 = handed_over_ns;
  std::this_thread::sleep_for(1500ms);  // not a wait: 1.5 s in which nothing may flip back
  EXPECT_TRUE(all_from(hand.since(window2), other, 10)) << "hand server after the kill";
  EXPECT_TRUE(all_from(arm.since(window2), other, 10)) << "arm server after the kill";

  // 3. A supervisor's mapper with strength 200 starts: it takes over both servers as soon as
  // its commands arrive, and keeps them.
  const std::int64_t supervisor_started = monotonic_ns();
  supervisor.emplace("teleop-mapper",
                     std::vector<std::string>{"--mapping", "joint", "--name", "mapper-supervisor",
                                              "--domain", domain.str(), "--qos", strong_qos});
  if (!eventually(
          [&] {
            return hand.last_source() == "mapper-supervisor" &&
                   arm.last_source() == "mapper-supervisor";
          },
          15s)) {
    // Everything that tells where it stopped: whether the servers still published, what each
    // followed, and what the supervisor mapped (its exit line, hence SIGTERM first).
    const std::optional<int> supervisor_exit = supervisor->stop(scaled(5s));
    std::size_t n = 0;
    const auto hand_states = hand.since(supervisor_started);
    const auto arm_states = arm.since(supervisor_started);
    FAIL() << "the stronger writer never took over; hand follows " << hand.last_source()
           << ", arm " << arm.last_source() << "; since it started " << hand_states.size()
           << " hand states (sources " << changes(hand_states, &n) << "), " << arm_states.size()
           << " arm states (sources " << changes(arm_states, &n) << ")\nsupervisor (exit "
           << (supervisor_exit ? std::to_string(*supervisor_exit) : std::string("none")) << "):\n"
           << supervisor->stderr_text() << "hand server:\n"
           << hand_server.stderr_text() << "arm server:\n"
           << arm_server.stderr_text() << "glove:\n"
           << glove.stderr_text();
  }
  std::printf("stronger writer obeyed by both servers %.0f ms after its start\n",
              static_cast<double>(monotonic_ns() - supervisor_started) * 1e-6);
  // States arrive in order: from the take-over on, every one must follow the supervisor.
  const std::int64_t window3 = monotonic_ns();
  std::this_thread::sleep_for(1500ms);  // not a wait: 1.5 s in which nothing may flip back
  EXPECT_TRUE(all_from(hand.since(window3), "mapper-supervisor", 10)) << "hand server";
  EXPECT_TRUE(all_from(arm.since(window3), "mapper-supervisor", 10)) << "arm server";
  for (const auto& e : hand.since(window3)) EXPECT_GE(e.writers, 2u);
  EXPECT_NE(supervisor->stderr_text().find("exclusive ownership, strength 200"), std::string::npos)
      << supervisor->stderr_text();

  // Over the whole run after start-up, each server changed source exactly twice: to the
  // survivor at the kill and to the supervisor.
  std::size_t n = 0;
  const std::string hand_changes = changes(hand.since(window1), &n);
  EXPECT_EQ(n, 2u) << "hand server sources: " << hand_changes;
  const std::string arm_changes = changes(arm.since(window1), &n);
  EXPECT_LE(n, 2u) << "arm server sources: " << arm_changes;
  EXPECT_NE(hand_server.stderr_text().find("hand-over"), std::string::npos);

  // 5 s: the glove and the tracker wait up to 2 s at exit for their readers' acknowledgments,
  // and a SIGKILLed mapper's reader stays matched until its lease runs out.
  EXPECT_EQ(glove.stop(scaled(5s)), 0) << glove.stderr_text();
  EXPECT_EQ(tracker.stop(scaled(5s)), 0) << tracker.stderr_text();
  EXPECT_EQ(supervisor->stop(2s), 0) << supervisor->stderr_text();
  EXPECT_EQ(survivor->stop(2s), 0) << survivor->stderr_text();
  EXPECT_EQ(arm_server.stop(2s), 0) << arm_server.stderr_text();
  EXPECT_EQ(hand_server.stop(2s), 0) << hand_server.stderr_text();
  EXPECT_EQ(sim.stop(2s), 0) << sim.stderr_text();
}

/// `text` holds a line that has every one of `parts`.
::testing::AssertionResult has_line_with(const std::string& text,
                                         const std::vector<std::string>& parts) {
  for (const std::string& line : lines_of(text)) {
    bool all = true;
    for (const std::string& p : parts) all = all && line.find(p) != std::string::npos;
    if (all) return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure() << "no line with all of the expected parts in:\n" << text;
}

// A mapper whose QoS file gives the command writers SHARED ownership never matches a server's
// EXCLUSIVE command reader (Fast DDS refuses the pair): both say so, naming the other
// participant and the policy (docs/qos.md, "Peers that never match"), where before the server
// only ended with "sent 0 commands".
TEST(Ownership, AServerAndAMapperOfIncompatibleOwnershipNameEachOtherAndThePolicy) {
  TestDomain domain;
  std::ifstream in(source_dir() + "/config/qos/default.xml");
  std::stringstream buf;
  buf << in.rdbuf();
  std::string xml = buf.str();
  const std::string from = "<ownership><kind>EXCLUSIVE</kind></ownership>";
  const std::string to = "<ownership><kind>SHARED</kind></ownership>";
  // The first two are the command writers' profiles (the readers' follow them).
  for (int i = 0; i < 2; ++i) {
    const auto pos = xml.find(from);
    ASSERT_NE(pos, std::string::npos) << "default.xml: no EXCLUSIVE writer profile left";
    xml.replace(pos, from.size(), to);
  }
  const std::string shared_qos = temp_path("shared_writers.xml");
  std::ofstream(shared_qos) << xml;

  Process hand_server("teleop-hand-server",
                      {"--domain", domain.str(), "--name", "server-exclusive"});
  Process mapper("teleop-mapper", {"--domain", domain.str(), "--qos", shared_qos, "--name",
                                   "mapper-shared", "--mapping", "joint"});
  const std::vector<std::string> server_says{
      "teleop/hand/command: the writer", "of participant 'mapper-shared'", "incompatible QoS",
      "ownership: the writer offers SHARED, the reader requests EXCLUSIVE"};
  const std::vector<std::string> mapper_says{
      "teleop/hand/command: the reader", "of participant 'server-exclusive'", "incompatible QoS",
      "ownership: the writer offers SHARED, the reader requests EXCLUSIVE"};
  EXPECT_TRUE(eventually(
      [&] {
        return has_line_with(hand_server.stderr_text(), server_says) &&
               has_line_with(mapper.stderr_text(), mapper_says);
      },
      10s));
  EXPECT_TRUE(has_line_with(hand_server.stderr_text(), server_says));
  EXPECT_TRUE(has_line_with(mapper.stderr_text(), mapper_says));
  EXPECT_EQ(mapper.stop(2s), 0) << mapper.stderr_text();
  EXPECT_EQ(hand_server.stop(2s), 0) << hand_server.stderr_text();
}

// A server in the ROS 2 mode (ros2.xml) and a mapper in the plain one carry the same project
// topic under two DDS names and never match; each names the other and its mode.
TEST(Ownership, AServerAndAMapperInTheOtherModeNameEachOther) {
  TestDomain domain;
  Process hand_server("teleop-hand-server",
                      {"--domain", domain.str(), "--qos", source_dir() + "/config/qos/ros2.xml",
                       "--name", "server-ros2"});
  Process mapper("teleop-mapper",
                 {"--domain", domain.str(), "--name", "mapper-plain", "--mapping", "joint"});
  const std::vector<std::string> server_says{"teleop/hand/command: the writer",
                                             "of participant 'mapper-plain'",
                                             "is in the plain mode", "they never match"};
  const std::vector<std::string> mapper_says{"teleop/hand/command: the reader",
                                             "of participant 'server-ros2'",
                                             "is in the ROS 2 mode", "rt/teleop/hand/command"};
  EXPECT_TRUE(eventually(
      [&] {
        return has_line_with(hand_server.stderr_text(), server_says) &&
               has_line_with(mapper.stderr_text(), mapper_says);
      },
      10s));
  EXPECT_TRUE(has_line_with(hand_server.stderr_text(), server_says));
  EXPECT_TRUE(has_line_with(mapper.stderr_text(), mapper_says));
  EXPECT_EQ(mapper.stop(2s), 0) << mapper.stderr_text();
  EXPECT_EQ(hand_server.stop(2s), 0) << hand_server.stderr_text();
}

}  // namespace
}  // namespace teleop::testing
