// teleop-waypoints under a pseudo-terminal, as a lab types at it: against the SIMULATED ADAPT
// hand (teleop-hand-sim --hand adapt behind teleop-hand-server --hand adapt) on a domain of
// the test's own. The keys move motors (the hand's measured motors follow), capture the 18
// waypoints and write the file; teleop-map's gesture mapping then plays them back from a
// mapping config that names the file. And: writing refused while waypoints are missing, a bad
// starting file refused with its name, the terminal's settings restored on every way out,
// and Ctrl-C or SIGTERM leaving the old file as it was.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <pty.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <termios.h>
#include <unistd.h>
#include <utmp.h>

#include <atomic>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

#include "support/process.hpp"
#include "support/pty.hpp"
#include "teleop/config/learned_config.hpp"
#include "teleop/config/mapping_config.hpp"
#include "teleop/core/time.hpp"
#include "teleop/dds/participant.hpp"
#include "teleop/gesture/gesture.hpp"
#include "teleop/synthetic/synthetic_gesture.hpp"
#include "teleop/waypoints/editor.hpp"

namespace teleop::testing {
namespace {

using namespace std::chrono_literals;

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream s(line);
  for (std::string f; std::getline(s, f, ',');) out.push_back(f);
  return out;
}

waypoints::EditorConfig adapt_editor() {
  waypoints::EditorConfig c;
  c.min.fill(0.0);
  c.max.fill(1.0);
  return c;
}

struct CommandRecord {
  std::uint64_t seq;
  std::int64_t stamp_ns, origin_stamp_ns;
  std::string source;
  MappingMode mode;
  std::int32_t gesture;
  double progress;
  std::vector<double> joints;
};

/// A domain of its own, and a record of the hand states and hand commands on it.
class Waypoints : public ::testing::Test {
 protected:
  Waypoints()
      : participant_({domain_.id(), "", "waypoints-test"}),
        state_reader_(participant_, dds::kHandState,
                      [this](const HandState& s, const dds::SampleMeta&) {
                        const std::lock_guard lock(mutex_);
                        states_.push_back(s);
                      }),
        command_reader_(
            participant_, dds::kHandCommand, [this](const HandCommand& c, const dds::SampleMeta&) {
              const std::lock_guard lock(mutex_);
              commands_.push_back({c.header().seq(), c.header().stamp_ns(),
                                   c.header().origin_stamp_ns(), c.header().source().c_str(),
                                   c.mode(), c.grasp_type(), c.progress(),
                                   std::vector<double>(c.joints().begin(), c.joints().end())});
            }) {}

  std::vector<std::string> with(std::vector<std::string> extra) const {
    extra.insert(extra.end(), {"--domain", domain_.str()});
    return extra;
  }
  /// The CAN section of both ends: SocketCAN when the environment names a device.
  std::string can_config(const std::string& name) const {
    const std::string path = temp_path(name);
    std::ofstream out(path);
    if (const char* device = std::getenv("TELEOP_TEST_CAN_DEVICE")) {
      out << "can: {interface: socketcan, device: " << device << "}\n";
    }
    return path;
  }
  std::optional<HandState> last_state() {
    const std::lock_guard lock(mutex_);
    if (states_.empty()) return std::nullopt;
    return states_.back();
  }
  std::vector<CommandRecord> commands() {
    const std::lock_guard lock(mutex_);
    return commands_;
  }

  TestDomain domain_;
  dds::Participant participant_;
  std::mutex mutex_;
  std::vector<HandState> states_;
  std::vector<CommandRecord> commands_;
  dds::Reader<HandStatePubSubType> state_reader_;
  dds::Reader<HandCommandPubSubType> command_reader_;
};

/// The keys that capture all 18 waypoints: at each, one motor more by a coarse step.
std::string capture_all_keys() {
  std::string keys;
  for (std::size_t g = 0; g < gesture::kGestures; ++g) {
    for (std::size_t l = 0; l < gesture::kWaypoints; ++l) {
      keys += "0123456789ab"[(g * gesture::kWaypoints + l) % gesture::kMotors];
      keys += "]c";
      keys += 'w';
    }
    keys += 'g';
  }
  return keys;
}

TEST_F(Waypoints, RecordsTheWaypointsOnTheSimulatedHandAndTheMappingPlaysThemBack) {
  Process sim("teleop-hand-sim", with({"--hand", "adapt", "--config", can_config("sim.yaml")}));
  Process server("teleop-hand-server",
                 with({"--hand", "adapt", "--config", can_config("server.yaml")}));
  ASSERT_TRUE(eventually([&] { return state_reader_.matched() >= 1 && last_state(); }, 10s))
      << server.stderr_text();
  const std::string out = temp_path("hand_waypoints.yaml");
  const termios before = fresh_terminal_settings();
  PtyProcess tool("teleop-waypoints", with({"--blank", "--out", out, "--name", "waypoints-lab"}));
  ASSERT_TRUE(tool.wait_for("publishing teleop/hand/command", 20s)) << tool.stderr_text();
  ASSERT_TRUE(eventually([&] { return !commands().empty(); }, 10s)) << tool.stderr_text();
  EXPECT_EQ(tool.settings().c_lflag & (ICANON | ECHO), 0u) << "not in raw mode while running";

  // Where the hand was: the tool's first commands, before any key.
  const std::vector<double> base = commands().front().joints;
  ASSERT_EQ(base.size(), 12u);
  waypoints::WaypointEditor expected(adapt_editor(), gesture::default_adapt_waypoints(), true);
  waypoints::KeyDecoder decoder;
  gesture::Motors start{};
  std::copy(base.begin(), base.end(), start.begin());
  expected.start_from(start);
  const auto both = [&](const std::string& keys) {
    tool.type(keys);
    for (const auto k : decoder.feed(keys.data(), keys.size())) expected.handle(k);
  };

  // Motor 3 up by 8 coarse steps, motor 11 (finger spread) by 4 and one fine step down: the
  // hand's measured motors get there.
  both("3]]]]]]]]b]]]]-");
  const double m3 = expected.target()[3], m11 = expected.target()[11];
  EXPECT_NEAR(m3, std::min(1.0, base[3] + 0.4), 1e-9);
  EXPECT_NEAR(m11, std::min(1.0, base[11] + 0.19), 1e-9);
  ASSERT_TRUE(eventually(
      [&] {
        const auto s = last_state();
        return s && s->status() == HAND_OK && s->joints().size() == 12 &&
               std::abs(s->joints()[3] - m3) < 0.002 && std::abs(s->joints()[11] - m11) < 0.002;
      },
      10s))
      << "the hand's motors 3 and 11: " << last_state()->joints()[3] << ", "
      << last_state()->joints()[11] << "; expected " << m3 << ", " << m11;
  EXPECT_EQ(std::string(last_state()->command_source().c_str()), "waypoints-lab");

  // All 18 waypoints, then the file.
  both(capture_all_keys());
  ASSERT_EQ(expected.missing(), "");
  const std::size_t at = tool.mark();
  both("s");
  ASSERT_TRUE(tool.wait_for("written " + out + " (18 waypoints)", 5s, at))
      << tool.output().substr(at);
  both("q");
  ASSERT_EQ(tool.wait(scaled(5s)), 0) << tool.stderr_text();
  EXPECT_TRUE(same_settings(tool.settings(), before)) << "the terminal is not as it was";
  EXPECT_NE(tool.output().rfind("\x1b[?25h\x1b[?1049l"), std::string::npos)
      << "the cursor and the screen are not given back";

  // It stopped publishing: the server goes stale, then to its safe pose.
  ASSERT_TRUE(eventually([&] { return last_state()->status() == HAND_SAFE_POSE; }, 5s))
      << "last status " << last_state()->status();
  EXPECT_EQ(sim.stop(scaled(5s)), 0);
  EXPECT_EQ(server.stop(scaled(5s)), 0);

  // The commands: one source, gesture mode, seq +1 each, stamps rising, 12 values in [0, 1]
  // that never change by more than the coarse step (0.05) from one command to the next.
  const auto cmds = commands();
  ASSERT_GT(cmds.size(), 20u);  // about a second of motion at 50 Hz
  for (std::size_t i = 0; i < cmds.size(); ++i) {
    const CommandRecord& c = cmds[i];
    EXPECT_EQ(c.source, "waypoints-lab");
    EXPECT_EQ(c.mode, MODE_GESTURE);
    EXPECT_EQ(c.origin_stamp_ns, c.stamp_ns);
    ASSERT_EQ(c.joints.size(), 12u);
    for (double v : c.joints) {
      EXPECT_GE(v, 0.0);
      EXPECT_LE(v, 1.0);
    }
    if (i == 0) continue;
    EXPECT_EQ(c.seq, cmds[i - 1].seq + 1) << "a command lost or repeated";
    EXPECT_GT(c.stamp_ns, cmds[i - 1].stamp_ns);
    for (std::size_t m = 0; m < 12; ++m) {
      EXPECT_LE(std::abs(c.joints[m] - cmds[i - 1].joints[m]), 0.05 + 1e-9)
          << "seq " << c.seq << " motor " << m;
    }
  }

  // The file holds what the keys captured, and a mapping config that names it uses it.
  EXPECT_FALSE(std::filesystem::exists(out + ".tmp"));
  EXPECT_EQ(config::load_waypoints_file(out), expected.table());
  EXPECT_EQ(expected.table()[0][0][0], std::min(1.0, base[0] + 0.05));
  const std::string mapping = temp_path("lab_mapping.yaml");
  std::ofstream(mapping) << "gesture:\n  model: " << source_dir()
                         << "/config/models/gesture_manus.model\n  waypoints_file: "
                         << std::filesystem::path(out).filename().string() << "\n";
  const config::MappingConfig loaded = config::load_mapping_config(mapping);
  ASSERT_EQ(loaded.learned.waypoints, expected.table());
  for (std::size_t g = 0; g < gesture::kGestures; ++g) {
    for (std::size_t l = 0; l < gesture::kWaypoints; ++l) {
      EXPECT_EQ(gesture::playback(loaded.learned.waypoints, gesture::gesture_at(g),
                                  static_cast<double>(l) / 5.0),
                expected.table()[g][l]);
    }
  }

  // teleop-map's gesture mapping (the mapper's code) on the synthetic operator: every command
  // is the playback of the captured waypoints, none of the shipped ones.
  synthetic::GestureScript script(synthetic::GestureScriptConfig{});
  const std::string in = temp_path("angles.csv");
  {
    std::ofstream csv(in);
    csv << "stamp_ns";
    for (int c = 0; c < 20; ++c) csv << ",v" << c;
    csv << "\n";
    csv.precision(17);
    for (int i = 0; i < 300; ++i) {
      csv << 1000 + i;
      for (double v : script.sample(i * 0.05).angles) csv << "," << v;
      csv << "\n";
    }
  }
  const std::string commands_csv = temp_path("commands.csv");
  Process map("teleop-map",
              {"--mapping", "gesture", "--config", mapping, "--in", in, "--out", commands_csv});
  ASSERT_EQ(map.wait(scaled(30s)), 0) << map.stderr_text();
  const auto lines = lines_of(slurp(commands_csv));
  ASSERT_EQ(lines.size(), 301u);
  std::size_t at_levels = 0, differing = 0;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const auto f = split(lines[i]);
    ASSERT_EQ(f.size(), 25u);
    const int g = std::stoi(f[2]);
    ASSERT_GE(g, 1);
    ASSERT_LE(g, 3);
    const double p = std::stod(f[12]);
    const gesture::Motors want =
        gesture::playback(expected.table(), static_cast<gesture::Gesture>(g), p);
    const gesture::Motors shipped =
        gesture::playback(gesture::default_adapt_waypoints(), static_cast<gesture::Gesture>(g), p);
    for (std::size_t m = 0; m < 12; ++m) EXPECT_EQ(std::stod(f[13 + m]), want[m]) << lines[i];
    if (want != shipped) ++differing;
    for (std::size_t l = 0; l < gesture::kWaypoints; ++l) {
      if (p != static_cast<double>(l) / 5.0) continue;
      ++at_levels;
      for (std::size_t m = 0; m < 12; ++m) {
        EXPECT_EQ(std::stod(f[13 + m]), expected.table()[static_cast<std::size_t>(g - 1)][l][m]);
      }
    }
  }
  EXPECT_GT(at_levels, 0u) << "no command at a waypoint level (p = 0 or 1 when clamped)";
  EXPECT_EQ(differing, lines.size() - 1);
}

TEST_F(Waypoints, PreviewsAGesturesPlaybackOnTheHand) {
  Process sim("teleop-hand-sim", with({"--hand", "adapt", "--config", can_config("sim.yaml")}));
  Process server("teleop-hand-server",
                 with({"--hand", "adapt", "--config", can_config("server.yaml")}));
  ASSERT_TRUE(eventually([&] { return state_reader_.matched() >= 1 && last_state(); }, 10s))
      << server.stderr_text();
  // Slow enough that the speed and step limits do not bind (the playback moves at most 1/s
  // here): the playback itself is published.
  PtyProcess tool("teleop-waypoints", with({"--out", temp_path("unused.yaml"), "--preview-s", "3",
                                            "--max-speed", "2", "--coarse-step", "0.2"}));
  ASSERT_TRUE(tool.wait_for("publishing teleop/hand/command", 20s)) << tool.stderr_text();
  const gesture::Waypoints& w = gesture::default_adapt_waypoints();
  tool.type("Gl");  // precision p = 0, and the hand there
  ASSERT_TRUE(eventually(
      [&] {
        const auto s = last_state();
        return s && std::abs(s->joints()[0] - w[2][0][0]) < 0.002 &&
               std::abs(s->joints()[11] - w[2][0][11]) < 0.002;
      },
      10s));
  const std::size_t at = tool.mark();
  tool.type("p");
  ASSERT_TRUE(tool.wait_for("preview done", 10s, at)) << tool.stderr_text();
  tool.type("q");
  ASSERT_EQ(tool.wait(scaled(5s)), 0) << tool.stderr_text();

  // A command is the playback at its p, on the 1e-4 grid; only after the publisher stalled
  // (a loaded machine) may it lag behind by the speed limit, catching up.
  double highest = 0.0, rising_max = 0.0;
  std::size_t in_preview = 0, exact = 0;
  for (const CommandRecord& c : commands()) {
    if (c.progress <= 0.0 || c.progress >= 1.0) continue;  // the waypoint's own p is 0
    ++in_preview;
    EXPECT_EQ(c.gesture, 3);
    const gesture::Motors want = gesture::playback(w, gesture::Gesture::kPrecision, c.progress);
    bool same = true;
    for (std::size_t m = 0; m < 12; ++m) {
      same = same && std::abs(c.joints[m] - std::round(want[m] * 10000.0) / 10000.0) < 1e-12;
    }
    if (same) ++exact;
    rising_max = std::max(rising_max, c.progress);
  }
  // 3 s at 50 Hz is 150 commands; on a loaded machine (seen: load 11 on 2 cores) a stall of
  // the tool, or of this test's reader (KEEP_LAST, as default.xml), costs some or most of them; the
  // sweep itself, 0 -> 1 -> 0 in time, is the editor's unit test.
  EXPECT_GT(in_preview, 10u);
  EXPECT_GT(exact, in_preview * 3 / 4)
      << exact << " of " << in_preview << " preview commands are the playback at their p";
  EXPECT_GT(rising_max, 0.5);
  {
    const std::lock_guard lock(mutex_);
    for (const HandState& s : states_) {
      if (s.joints().size() == 12) highest = std::max(highest, s.joints()[0]);
    }
  }
  EXPECT_GT(highest, w[2][0][0] + 0.2) << "the hand follows the preview toward precision p = 1";
}

TEST_F(Waypoints, WithASupervisorsStrengthTakesTheHandFromAMapperAndGivesItBack) {
  Process sim("teleop-hand-sim", with({"--hand", "adapt", "--config", can_config("sim.yaml")}));
  Process server("teleop-hand-server",
                 with({"--hand", "adapt", "--config", can_config("server.yaml")}));
  // A mapper stand-in: this test's writer, strength 100 as in every shipped QoS file.
  dds::Writer<HandCommandPubSubType> mapper(participant_, dds::kHandCommand);
  std::atomic<bool> stop{false};
  std::thread mapping([&] {
    for (std::uint64_t seq = 0; !stop; ++seq) {
      HandCommand c;
      c.header().seq(seq);
      c.header().stamp_ns(realtime_ns());
      c.header().origin_stamp_ns(c.header().stamp_ns());
      c.header().source("mapper-stand-in");
      c.mode(MODE_GESTURE);
      c.joints(std::vector<double>(12, 0.2));
      (void)mapper.write(c);
      std::this_thread::sleep_for(20ms);  // not a wait: the stand-in mapper's 50 Hz
    }
  });
  struct Join {
    std::atomic<bool>& stop;
    std::thread& t;
    ~Join() {
      stop = true;
      t.join();
    }
  } join{stop, mapping};
  const auto source = [&] {
    const auto s = last_state();
    return s ? std::string(s->command_source().c_str()) : std::string();
  };
  ASSERT_TRUE(eventually(
      [&] {
        const auto s = last_state();
        return source() == "mapper-stand-in" && std::abs(s->joints()[3] - 0.2) < 0.001;
      },
      20s))
      << server.stderr_text();

  // docs/waypoints.md: a copy of the QoS file whose hand command writer has strength 200.
  std::string qos = slurp(source_dir() + "/config/qos/default.xml");
  const std::string from = "<ownershipStrength><value>100</value></ownershipStrength>";
  const std::size_t at_strength = qos.find(from, qos.find("profile_name=\"teleop/hand/command\""));
  ASSERT_NE(at_strength, std::string::npos);
  qos.replace(at_strength, from.size(),
              "<ownershipStrength><value>200</value></ownershipStrength>");
  const std::string strong = temp_path("supervisor.xml");
  std::ofstream(strong) << qos;
  PtyProcess tool("teleop-waypoints", with({"--out", temp_path("unused.yaml"), "--qos", strong,
                                            "--name", "waypoints-supervisor"}));
  ASSERT_TRUE(eventually([&] { return source() == "waypoints-supervisor"; }, 20s))
      << tool.stderr_text();
  ASSERT_TRUE(tool.wait_for("commands applied from 'waypoints-supervisor'", 5s));
  // It started where the mapper had put the hand, and moves it from there.
  tool.type("3]]");
  ASSERT_TRUE(eventually(
      [&] {
        const auto s = last_state();
        return s && source() == "waypoints-supervisor" && std::abs(s->joints()[3] - 0.3) < 0.002 &&
               std::abs(s->joints()[4] - 0.2) < 0.002;
      },
      10s))
      << "source " << source() << ", motors 3 and 4 at " << last_state()->joints()[3] << ", "
      << last_state()->joints()[4];
  tool.type("q");
  ASSERT_EQ(tool.wait(scaled(5s)), 0) << tool.stderr_text();
  // The tool gone, the server obeys the mapper again.
  EXPECT_TRUE(eventually([&] { return source() == "mapper-stand-in"; }, 10s)) << source();
}

TEST_F(Waypoints, RefusesToWriteWhileWaypointsAreMissingAndAsksBeforeQuitting) {
  const std::string out = temp_path("never.yaml");
  const termios before = fresh_terminal_settings();
  PtyProcess tool("teleop-waypoints", with({"--blank", "--out", out}));
  ASSERT_TRUE(tool.wait_for("NOT publishing (waiting for the hand's state)", 10s))
      << tool.stderr_text();
  std::size_t at = tool.mark();
  tool.type("cs");
  ASSERT_TRUE(tool.wait_for("not written: missing power p=0.2, power p=0.4", 5s, at))
      << tool.output().substr(at);
  EXPECT_FALSE(std::filesystem::exists(out));
  at = tool.mark();
  tool.type("q");
  ASSERT_TRUE(tool.wait_for("unsaved captures: q again quits without writing", 5s, at));
  EXPECT_TRUE(tool.running());
  tool.type("q");
  ASSERT_EQ(tool.wait(scaled(5s)), 0) << tool.stderr_text();
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_FALSE(std::filesystem::exists(out + ".tmp"));
  EXPECT_TRUE(same_settings(tool.settings(), before));
  EXPECT_NE(tool.stderr_text().find("captures not written"), std::string::npos)
      << tool.stderr_text();
}

TEST_F(Waypoints, RefusesABadStartingFileWithItsNameAndLeavesTheTerminalAlone) {
  const std::string bad = temp_path("bad_source.yaml");
  std::ofstream(bad)
      << "gesture:\n  waypoints:\n    power: [[0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]]\n";
  const std::string out = temp_path("out.yaml");
  const termios before = fresh_terminal_settings();
  PtyProcess tool("teleop-waypoints", with({"--from", bad, "--out", out}));
  ASSERT_EQ(tool.wait(scaled(10s)), 2) << tool.stderr_text();
  EXPECT_NE(tool.stderr_text().find(
                bad + ": gesture.waypoints.power: got a list of 1, expected a list of 6 lists"),
            std::string::npos)
      << tool.stderr_text();
  EXPECT_TRUE(same_settings(tool.settings(), before));
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(WaypointsOptions, HelpListsTheKeys) {
  Process help("teleop-waypoints", {"--help"});
  ASSERT_EQ(help.wait(scaled(10s)), 0);
  EXPECT_NE(help.stdout_text().find("--out TEXT REQUIRED"), std::string::npos)
      << help.stdout_text();
  EXPECT_NE(help.stdout_text().find("Keys: 0-9 a b or left/right select a motor"),
            std::string::npos)
      << help.stdout_text();
}

TEST(WaypointsOptions,
     RefuseAHandOfAnotherShapeAnOutputNowhereAndABadConfigBeforeTouchingTheTerminal) {
  const std::string out = temp_path("out.yaml");
  Process sah("teleop-waypoints", {"--hand", "sah", "--out", out});
  ASSERT_EQ(sah.wait(scaled(10s)), 2);
  EXPECT_NE(sah.stderr_text().find(
                "command line: --hand: got 'sah' (id 1: 13 joints in rad, modes joint|pose), "
                "expected a hand of 12 motors (motor units) taking gesture commands"),
            std::string::npos)
      << sah.stderr_text();
  const std::string nowhere = temp_path("no_such_folder") + "/out.yaml";
  Process folder("teleop-waypoints", {"--out", nowhere});
  ASSERT_EQ(folder.wait(scaled(10s)), 2);
  EXPECT_NE(folder.stderr_text().find("command line: --out: got '" + nowhere +
                                      "', expected a file in an existing folder this user may "
                                      "write"),
            std::string::npos)
      << folder.stderr_text();
  const std::string bad = temp_path("waypoints.yaml");
  std::ofstream(bad) << "fine_step: 0.1\ncoarse_step: 0.05\n";
  Process config("teleop-waypoints", {"--config", bad, "--out", out});
  ASSERT_EQ(config.wait(scaled(10s)), 2);
  EXPECT_NE(
      config.stderr_text().find(bad + ": fine_step: got 0.1, expected at most coarse_step (0.05)"),
      std::string::npos)
      << config.stderr_text();
  // The shipped file is accepted; without a terminal the tool then stops (exit 1).
  Process shipped("teleop-waypoints",
                  {"--config", source_dir() + "/config/components/waypoints.yaml", "--out", out});
  ASSERT_EQ(shipped.wait(scaled(10s)), 1);
  EXPECT_NE(shipped.stderr_text().find("standard input is not a terminal"), std::string::npos)
      << shipped.stderr_text();
  EXPECT_FALSE(std::filesystem::exists(out));
}

/// Ctrl-C on the terminal, or SIGTERM: the tool ends, the terminal is as it was, and the
/// waypoint file it would have written keeps its old contents, with no half-written copy.
class WaypointsInterrupted : public Waypoints, public ::testing::WithParamInterface<const char*> {};

TEST_P(WaypointsInterrupted, LeavesTheOldFileWholeAndTheTerminalAsItWas) {
  const std::string out = temp_path("kept.yaml");
  const std::string old = config::waypoints_file_text(gesture::default_adapt_waypoints(), "old");
  std::ofstream(out) << old;
  const termios before = fresh_terminal_settings();
  PtyProcess tool("teleop-waypoints", with({"--out", out}));
  ASSERT_TRUE(tool.wait_for("all 18 waypoints present", 10s)) << tool.stderr_text();
  const std::size_t at = tool.mark();
  tool.type("5]]c");
  ASSERT_TRUE(tool.wait_for("captured power p=0", 5s, at));
  if (std::string(GetParam()) == "ctrl-c") {
    tool.type("\x03");
  } else {
    ASSERT_EQ(kill(tool.pid(), SIGTERM), 0);
  }
  ASSERT_EQ(tool.wait(scaled(5s)), 0) << tool.stderr_text();
  EXPECT_TRUE(same_settings(tool.settings(), before));
  EXPECT_EQ(slurp(out), old);
  EXPECT_FALSE(std::filesystem::exists(out + ".tmp"));
  EXPECT_NE(tool.stderr_text().find("captures not written"), std::string::npos)
      << tool.stderr_text();
  EXPECT_NE(tool.stderr_text().find("stopped publishing teleop/hand/command"), std::string::npos);
}

INSTANTIATE_TEST_SUITE_P(Signals, WaypointsInterrupted, ::testing::Values("ctrl-c", "sigterm"),
                         [](const auto& param_info) {
                           return std::string(param_info.param) == "ctrl-c" ? "CtrlC" : "Sigterm";
                         });

}  // namespace
}  // namespace teleop::testing
