// Paper 2's lab workflow end to end, as docs/dataset.md and the README give it, with SIMULATED
// operators (teleop-glove --operator gesture --script collect, following teleop-collect's
// prompts over DDS) and the SIMULATED ADAPT hand (teleop-hand-sim --hand adapt behind
// teleop-hand-server --hand adapt, over the CAN protocol):
//   collect   two operators of other hand sizes, each on a domain of its own, one of them
//             with the hand: the direct steps drive the hand to each setting;
//   train     teleop-train --data on both data sets;
//   eval      teleop-eval --data, leave-one-operator-out: each operator's gestures are
//             classified by models trained on the other operator only;
//   waypoints teleop-waypoints at a terminal changes one waypoint on the hand and writes the
//             file;
//   run       teleop-mapper with the trained models and that file drives the hand from a third, scripted
//             operator the models never saw, and the gestures it recognises are the ones
//             the script performs (the glove's `performed`, which no model sees).
// And the collector at a terminal (keys: pause, redo, Enter, Ctrl-C keeping what is complete)
// and its refusals: an existing data set, a glove of another model.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>

#include "support/process.hpp"
#include "support/pty.hpp"
#include "teleop/config/learned_config.hpp"
#include "teleop/dds/participant.hpp"
#include "teleop/gesture/gesture.hpp"

namespace teleop::testing {
namespace {

using namespace std::chrono_literals;

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> f;
  std::stringstream in(line);
  for (std::string x; std::getline(in, x, ',');) f.push_back(x);
  return f;
}

std::string write_text(const std::string& name, const std::string& text) {
  const std::string path = temp_path(name);
  std::ofstream(path) << text;
  return path;
}

/// A scripted operator's glove config: paper 2's gesture operator of this seed and hand size.
std::string glove_config(const std::string& name, int seed, double length, double width,
                         const std::string& script) {
  std::ostringstream y;
  y << "operator: gesture\nrate_hz: 100\nsynthetic: {script: " << script << "}\n"
    << "gesture_operator: {seed: " << seed << ", hand_length_cm: " << length
    << ", hand_width_cm: " << width << "}\n";
  return write_text(name, y.str());
}

// A small protocol: 3 motions per gesture, one round of the six levels, 18 direct pairs.
const std::vector<std::string> kProtocol{
    "--classifier-repetitions", "3", "--progress-repetitions", "1", "--direct-pairs", "18",
    "--prepare-s", "0.4", "--move-s", "0.8", "--settle-s", "0.4", "--hold-s", "0.3",
    "--match-s", "0.5"};

struct HandRecord {
  std::mutex mutex;
  std::vector<HandState> states;
  std::vector<HandCommand> commands;
  std::map<std::int64_t, int> performed;  // glove stamp_ns: the gesture the script performed
};

TEST(LabWorkflow, CollectTrainEvaluateAndRunOnTheSimulatedAdaptHand) {
  TestDomain hand_domain, other_domain;
  const auto on = [](const TestDomain& d, std::vector<std::string> args) {
    args.insert(args.end(), {"--domain", d.str()});
    return args;
  };
  HandRecord rec;
  dds::Participant observer({hand_domain.id(), "", "lab-test"});
  dds::Reader<HandStatePubSubType> states(observer, dds::kHandState,
                                          [&](const HandState& s, const dds::SampleMeta&) {
                                            const std::lock_guard lock(rec.mutex);
                                            rec.states.push_back(s);
                                          });
  dds::Reader<GloveSamplePubSubType> gloves(observer, dds::kGlove,
                                            [&](const GloveSample& g, const dds::SampleMeta&) {
                                              const std::lock_guard lock(rec.mutex);
                                              rec.performed[g.header().stamp_ns()] = g.performed();
                                            });
  dds::Reader<HandCommandPubSubType> commands(observer, dds::kHandCommand,
                                              [&](const HandCommand& c, const dds::SampleMeta&) {
                                                const std::lock_guard lock(rec.mutex);
                                                rec.commands.push_back(c);
                                              });
  Process sim("teleop-hand-sim", on(hand_domain, {"--hand", "adapt"}));
  Process server("teleop-hand-server", on(hand_domain, {"--hand", "adapt"}));
  ASSERT_TRUE(eventually(
      [&] {
        const std::lock_guard lock(rec.mutex);
        return !rec.states.empty();
      },
      10s))
      << server.stderr_text();

  // ---- collect: alice with the hand, bob on a domain of his own (the hand obeys one) ----
  const std::string alice = temp_path("data/alice"), bob = temp_path("data/bob");
  std::vector<std::string> a_args{"--out", alice, "--operator", "alice", "--hand-length", "22.6",
                                  "--hand-width", "12.3", "--name", "collect-alice"};
  a_args.insert(a_args.end(), kProtocol.begin(), kProtocol.end());
  std::vector<std::string> b_args{"--out", bob, "--operator", "bob", "--hand", "none",
                                  "--hand-length", "17.7", "--hand-width", "10.9", "--seed", "2"};
  b_args.insert(b_args.end(), kProtocol.begin(), kProtocol.end());
  Process collect_a("teleop-collect", on(hand_domain, a_args));
  Process collect_b("teleop-collect", on(other_domain, b_args));
  Process glove_a("teleop-glove",
                  on(hand_domain, {"--config", glove_config("alice.yaml", 11, 22.6, 12.3, "collect")}));
  Process glove_b("teleop-glove",
                  on(other_domain, {"--config", glove_config("bob.yaml", 12, 17.7, 10.9, "collect")}));
  // The protocol: 9 x 1.2 s + 18 x 0.7 s + 18 x about 0.8 s, about 40 s.
  ASSERT_EQ(collect_a.wait(scaled(120s)), 0) << collect_a.stderr_text();
  ASSERT_EQ(collect_b.wait(scaled(30s)), 0) << collect_b.stderr_text();
  EXPECT_EQ(glove_a.wait(scaled(10s)), 0) << "the scripted operator stops when the collector is done\n"
                                          << glove_a.stderr_text();
  EXPECT_EQ(glove_b.wait(scaled(10s)), 0) << glove_b.stderr_text();
  const std::string a_log = collect_a.stderr_text();
  EXPECT_NE(a_log.find("kept 45 of 45 labels (9 classifier, 18 progress, 18 direct)"),
            std::string::npos)
      << a_log;
  EXPECT_NE(a_log.find("checked: the data set reads back whole"), std::string::npos) << a_log;
  for (const std::string& dir : {alice, bob}) {
    for (const char* f : {"manifest.yaml", "glove.csv", "labels.csv", "dataset.yaml"}) {
      EXPECT_TRUE(std::filesystem::exists(dir + "/" + f)) << dir << "/" << f;
    }
    EXPECT_NE(slurp(dir + "/dataset.yaml").find("status: complete"), std::string::npos);
    // Collected from a scripted operator: marked SIMULATED, as teleop-dataset simulate marks its own.
    EXPECT_NE(slurp(dir + "/dataset.yaml").find("notes: SIMULATED operator (a scripted glove"),
              std::string::npos)
        << slurp(dir + "/dataset.yaml");
  }
  // The direct steps drove the hand. The last pair moved one finger group (the spread,
  // motor 11), which the hand may still be moving to at 0.5 units/s; every other motor was set
  // pairs earlier and reached: the collector's last command is the setting there, and the
  // hand's measured motors follow the commands.
  {
    const auto labels = lines_of(slurp(alice + "/labels.csv"));
    ASSERT_EQ(labels.size(), 1u + 45);
    const auto last = split(labels.back());
    ASSERT_EQ(last.size(), 18u);
    ASSERT_EQ(last[0], "direct");
    const std::lock_guard lock(rec.mutex);
    std::size_t from_collector = 0;
    std::vector<double> commanded;
    for (const HandCommand& c : rec.commands) {
      if (std::string(c.header().source().c_str()) != "collect-alice") continue;
      ++from_collector;
      EXPECT_EQ(c.mode(), MODE_DIRECT);
      commanded.assign(c.joints().begin(), c.joints().end());
    }
    EXPECT_GT(from_collector, 500u) << "commands published at 50 Hz while collecting";
    ASSERT_EQ(commanded.size(), 12u);
    for (std::size_t m = 0; m < 11; ++m) {
      EXPECT_NEAR(commanded[m], std::stod(last[6 + m]), 1e-6) << "motor " << m;
    }
    const HandState* state = nullptr;
    for (auto it = rec.states.rbegin(); it != rec.states.rend() && state == nullptr; ++it) {
      if (std::string(it->command_source().c_str()) == "collect-alice" &&
          it->status() == HAND_OK && it->joints().size() == 12) {
        state = &*it;
      }
    }
    ASSERT_NE(state, nullptr) << "no OK hand state under the collector's commands";
    for (std::size_t m = 0; m < 11; ++m) {
      EXPECT_NEAR(state->joints()[m], commanded[m], 0.05) << "the hand's motor " << m;
    }
  }

  // ---- train ----
  const std::string models = temp_path("models");
  Process train("teleop-train", {"--data", alice, bob, "--out-dir", models, "--max-epochs", "50"});
  ASSERT_EQ(train.wait(scaled(120s)), 0) << train.stderr_text();

  // ---- eval: leave-one-operator-out ----
  const std::string looo = temp_path("looo");
  Process eval("teleop-eval", {"--data", alice, bob, "--out-dir", looo, "--max-epochs", "50"});
  ASSERT_EQ(eval.wait(scaled(120s)), 0) << eval.stderr_text();
  const std::string table = eval.stdout_text();
  EXPECT_NE(table.find("Leave-one-operator-out on 2 operators, 2 data sets"), std::string::npos)
      << table;
  std::map<std::string, std::pair<long, long>> right_of;  // operator: (right, all)
  for (const std::string& row : lines_of(slurp(looo + "/looo_confusion.csv"))) {
    const auto f = split(row);
    if (f.size() != 5 || f[0] == "operator" || f[0] == "all") continue;
    const long counts[3] = {std::stol(f[2]), std::stol(f[3]), std::stol(f[4])};
    const int labelled = f[1] == "power" ? 0 : f[1] == "semi-power" ? 1 : 2;
    right_of[f[0]].first += counts[labelled];
    right_of[f[0]].second += counts[0] + counts[1] + counts[2];
  }
  ASSERT_EQ(right_of.size(), 2u) << slurp(looo + "/looo_confusion.csv");
  for (const auto& [op, n] : right_of) {
    ASSERT_GT(n.second, 200) << op;
    // Three classes (chance: 33 %); the first samples of each motion are the open hand,
    // which every gesture shares, so no classifier gets them all.
    EXPECT_GT(static_cast<double>(n.first) / static_cast<double>(n.second), 0.6)
        << op << "'s gestures classified by models trained on the other operator\n"
        << table;
  }

  // ---- waypoints: the closed power grasp's finger spread 0.2 lower, captured on the hand ----
  const std::string waypoints_file = temp_path("lab_waypoints.yaml");
  {
    PtyProcess tool("teleop-waypoints", on(hand_domain, {"--out", waypoints_file, "--name",
                                                         "waypoints-lab"}));
    ASSERT_TRUE(tool.wait_for("publishing teleop/hand/command", 20s)) << tool.stderr_text();
    // Power's waypoint p = 1 (5 x w), its values (l), motor 11 (b) 4 coarse steps down,
    // captured (c), the file written (s), quit (q).
    const std::size_t at = tool.mark();
    tool.type("wwwwwlb[[[[c");
    ASSERT_TRUE(tool.wait_for("captured power p=1", 5s, at)) << tool.output().substr(at);
    tool.type("s");
    // The file is written atomically, fsync'd: on a disk busy with a build, seconds.
    ASSERT_TRUE(tool.wait_for("written " + waypoints_file + " (18 waypoints)", 30s, at))
        << tool.output().substr(at);
    tool.type("q");
    ASSERT_EQ(tool.wait(scaled(10s)), 0) << tool.stderr_text();
  }
  const gesture::Waypoints captured = config::load_waypoints_file(waypoints_file);
  const double spread = captured[0][5][11];
  EXPECT_NEAR(spread, gesture::default_adapt_waypoints()[0][5][11] - 0.2, 1e-9);

  // ---- run: the trained models and the waypoints drive the hand from an operator the models
  // never saw ----
  const std::string mapping_path = write_text(
      "lab_mapping.yaml", "gesture:\n  model: " + models + "/gesture_manus.model\n  waypoints_file: " +
                              waypoints_file + "\n");
  {
    const std::lock_guard lock(rec.mutex);
    rec.states.clear();
    rec.commands.clear();
  }
  Process mapper("teleop-mapper", on(hand_domain, {"--mapping", "gesture", "--config", mapping_path,
                                                   "--name", "mapper-lab"}));
  Process glove("teleop-glove",
                on(hand_domain, {"--config", glove_config("carol.yaml", 13, 20.4, 11.0, "tasks"),
                                 "--duration", "9", "--wait-readers", "2"}));
  std::size_t states_at_end = 0;
  ASSERT_EQ(glove.wait(scaled(40s)), 0) << glove.stderr_text();
  {
    const std::lock_guard lock(rec.mutex);
    states_at_end = rec.states.size();
  }
  // The glove exits once the mapper acknowledged its samples; the server's state turns stale
  // once their commands stopped coming: the whole stream went through.
  EXPECT_TRUE(wait_until(
      [&] {
        const std::lock_guard lock(rec.mutex);
        for (std::size_t i = states_at_end; i < rec.states.size(); ++i) {
          if (rec.states[i].status() == HAND_STALE_COMMAND) return true;
        }
        return false;
      },
      5s, "a stale hand state after the glove's last sample"));
  EXPECT_EQ(mapper.stop(scaled(5s)), 0) << mapper.stderr_text();
  const std::lock_guard lock(rec.mutex);
  std::size_t ok = 0, from_mapper = 0;
  for (const HandState& s : rec.states) {
    if (s.status() == HAND_OK && std::string(s.command_source().c_str()) == "mapper-lab") ++ok;
  }
  // The gesture the mapper recognises against the one the script performs (the glove sample
  // a command derives from: its origin_stamp_ns), where the command says the hand is more
  // than half closed (the open hand is every gesture's start).
  std::size_t judged = 0, right = 0, closed_power = 0, power = 0;
  double power_max_progress = 0;
  for (const HandCommand& c : rec.commands) {
    if (std::string(c.header().source().c_str()) != "mapper-lab") continue;
    ++from_mapper;
    EXPECT_EQ(c.mode(), MODE_GESTURE);
    ASSERT_EQ(c.joints().size(), 12u);
    if (c.grasp_type() == 1) {
      ++power;
      power_max_progress = std::max(power_max_progress, c.progress());
    }
    if (c.grasp_type() == 1) {
      // Near the closed power grasp, where the captured waypoint is below the built-in one:
      // every power command at a progress where the two tables differ by more than 0.03 (the
      // tolerance below is 0.02) must
      // be the captured table played back at its progress (so the check tells them apart,
      // whatever progress the trained regression reaches in this run).
      const gesture::Motors want = gesture::playback(captured, gesture::gesture_at(0), c.progress());
      const gesture::Motors builtin =
          gesture::playback(gesture::default_adapt_waypoints(), gesture::gesture_at(0), c.progress());
      if (std::abs(want[11] - builtin[11]) > 0.03) {
        ++closed_power;
        EXPECT_NEAR(c.joints()[11], want[11], 0.02) << "progress " << c.progress();
      }
    }
    const auto g = rec.performed.find(c.header().origin_stamp_ns());
    if (g == rec.performed.end() || g->second < 1 || c.progress() < 0.5) continue;
    ++judged;
    if (c.grasp_type() == g->second) ++right;
  }
  std::printf("run: %zu commands from the mapper, %zu power grasp (highest progress %.3f), %zu "
              "where the captured and built-in waypoints differ by more than 0.03; %zu of %zu "
              "judged name the gesture performed\n",
              from_mapper, power, power_max_progress, closed_power, right, judged);
  EXPECT_GT(from_mapper, 500u) << mapper.stderr_text();
  EXPECT_GT(ok, 100u) << "hand states OK under the mapper's commands";
  // A few suffice (each is checked above); in a normal run there are a few hundred, but a
  // collection starved of CPU trains a regression that may top out near 0.93 (seen in CI).
  EXPECT_GE(closed_power, 5u) << "power-grasp commands where the captured waypoints differ from "
                                   "the built-in ones by more than 0.03; of "
                                << power << " power-grasp commands, the highest progress "
                                << power_max_progress;
  ASSERT_GT(judged, 100u);
  EXPECT_GT(static_cast<double>(right) / static_cast<double>(judged), 0.7)
      << right << " of " << judged << " commands name the gesture performed";
}

TEST(LabWorkflow, TheCollectorAtATerminalPausesRedoesConfirmsAndKeepsWhatIsCompleteOnCtrlC) {
  TestDomain domain;
  const std::string dir = temp_path("at_terminal");
  const termios before = fresh_terminal_settings();
  // Two motions per gesture, two direct pairs; a match lasts until Enter (at most 60 s).
  PtyProcess tool("teleop-collect",
                  {"--out", dir, "--operator", "dana", "--hand", "none", "--domain", domain.str(),
                   "--classifier-repetitions", "2", "--progress-repetitions", "0",
                   "--direct-pairs", "2", "--prepare-s", "0.3", "--move-s", "0.6", "--hold-s",
                   "0.3", "--match-s", "60"});
  ASSERT_TRUE(tool.wait_for("waiting for the first glove sample", 20s)) << tool.stderr_text();
  Process glove("teleop-glove", {"--domain", domain.str(), "--config",
                                 glove_config("dana.yaml", 14, 19.0, 11.0, "collect")});
  ASSERT_TRUE(tool.wait_for("CLOSE your hand in the power grasp", 20s)) << tool.stderr_text();

  // Space pauses, space resumes: the step starts over.
  std::size_t from = tool.mark();
  tool.type(" ");
  ASSERT_TRUE(tool.wait_for("paused (space resumes", 5s, from)) << tool.output().substr(from);
  from = tool.mark();
  tool.type(" ");
  ASSERT_TRUE(tool.wait_for("resumed: step 1 starts over", 5s, from));
  // In step 2, paused (so that the key cannot come late): r drops step 1's label and plays
  // step 1 again.
  ASSERT_TRUE(tool.wait_for("step 2/8", 10s, from));
  from = tool.mark();
  tool.type(" ");
  ASSERT_TRUE(tool.wait_for("paused (space resumes", 5s, from)) << tool.output().substr(from);
  from = tool.mark();
  tool.type("r");
  ASSERT_TRUE(tool.wait_for("redo: step 1 again (its label dropped)", 5s, from))
      << tool.output().substr(from);
  // The direct pairs wait for Enter (the match lasts 60 s otherwise).
  ASSERT_TRUE(tool.wait_for("match the hand with your fingers", 20s, from));
  const auto matching = std::chrono::steady_clock::now();
  for (int pair = 0; pair < 2; ++pair) {
    // Not a wait: the SIMULATED operator's time to match the setting, as a person takes it.
    std::this_thread::sleep_for(800ms);
    tool.type("\r");
    if (pair == 0) {
      ASSERT_TRUE(tool.wait_for("direct pair 2/2", 5s, from));
    }
  }
  // Exit 1: the data set is complete, but has no progress hold (below).
  const auto code = tool.wait(scaled(20s));
  ASSERT_EQ(code, 1) << tool.stderr_text();
  EXPECT_LT(std::chrono::steady_clock::now() - matching, 20s) << "Enter ended the matches";
  EXPECT_TRUE(same_settings(tool.settings(), before)) << "the terminal's settings not restored";
  const std::string log = tool.stderr_text();
  EXPECT_NE(log.find("the protocol is done: kept 8 of 8 labels (6 classifier, 0 progress, 2 "
                     "direct)"),
            std::string::npos)
      << log;
  EXPECT_NE(log.find(" 1 redos"), std::string::npos) << log;
  // 2 direct pairs and no progress hold: written, complete, and refused by the readers for
  // the missing kind, which the tool says.
  EXPECT_NE(slurp(dir + "/dataset.yaml").find("status: complete"), std::string::npos);
  EXPECT_NE(log.find("will refuse it: " + dir + "/labels.csv: gesture 1 (power) is held at 0 "
                     "progress levels, expected at least 2"),
            std::string::npos)
      << log;
  (void)glove.wait(scaled(5s));

  // Ctrl-C in the second motion: the motions completed before it are kept, the rest is not.
  const std::string cut = temp_path("cut");
  PtyProcess again("teleop-collect",
                   {"--out", cut, "--operator", "dana", "--hand", "none", "--domain", domain.str(),
                    "--classifier-repetitions", "3", "--progress-repetitions", "0",
                    "--direct-pairs", "0", "--prepare-s", "0.3", "--move-s", "0.6"});
  Process glove2("teleop-glove", {"--domain", domain.str(), "--config",
                                  glove_config("dana2.yaml", 15, 19.0, 11.0, "collect")});
  ASSERT_TRUE(again.wait_for("step 2/", 20s)) << again.stderr_text();
  again.type("\x03");
  EXPECT_EQ(again.wait(scaled(10s)), 1) << again.stderr_text();
  const std::string cut_log = again.stderr_text();
  // The motions completed before the key (one, or more if it came late), and not the rest.
  const std::size_t at = cut_log.find("kept ");
  ASSERT_NE(at, std::string::npos) << cut_log;
  const std::size_t kept = std::stoul(cut_log.substr(at + 5));
  EXPECT_GE(kept, 1u) << cut_log;
  EXPECT_LT(kept, 9u) << cut_log;
  EXPECT_NE(cut_log.find("kept " + std::to_string(kept) + " of 9 labels"), std::string::npos)
      << cut_log;
  EXPECT_NE(cut_log.find("teleop-train and teleop-eval will refuse it"), std::string::npos)
      << cut_log;
  EXPECT_EQ(lines_of(slurp(cut + "/labels.csv")).size(), 1u + kept);
  EXPECT_NE(slurp(cut + "/manifest.yaml").find("status: complete"), std::string::npos);
  EXPECT_TRUE(same_settings(again.settings(), before));
  (void)glove2.stop(scaled(5s));
}

TEST(LabWorkflow, AKilledCollectionIsRefusedThenRecoveredWithWhatReachedTheDisk) {
  TestDomain domain;
  const std::string dir = temp_path("killed");
  Process collect("teleop-collect",
                  {"--out", dir, "--operator", "erin", "--hand", "none", "--domain", domain.str(),
                   "--classifier-repetitions", "3", "--progress-repetitions", "1",
                   "--direct-pairs", "200", "--prepare-s", "0.2", "--move-s", "0.5",
                   "--settle-s", "0.2", "--hold-s", "0.2", "--match-s", "0.2"});
  Process glove("teleop-glove", {"--domain", domain.str(), "--config",
                                 glove_config("erin.yaml", 16, 21.0, 11.5, "collect")});
  // Into the direct pairs: labels.csv holds 4 of them.
  const auto direct_labels = [&] {
    std::size_t n = 0;
    for (const std::string& l : lines_of(slurp(dir + "/labels.csv"))) n += l.rfind("direct,", 0) == 0;
    return n;
  };
  ASSERT_TRUE(eventually([&] { return direct_labels() >= 4; }, 60s)) << collect.stderr_text();
  ASSERT_EQ(kill(collect.pid(), SIGKILL), 0);
  EXPECT_EQ(collect.wait(scaled(5s)), 128 + SIGKILL);
  const std::size_t on_disk = lines_of(slurp(dir + "/labels.csv")).size() - 1;
  (void)glove.stop(scaled(5s));

  Process refused("teleop-dataset", {"inspect", dir});
  EXPECT_EQ(refused.wait(scaled(10s)), 2);
  EXPECT_NE(refused.stderr_text().find("teleop-dataset recover " + dir), std::string::npos)
      << refused.stderr_text();
  Process recover("teleop-dataset", {"recover", dir});
  ASSERT_EQ(recover.wait(scaled(20s)), 0) << recover.stderr_text();
  const std::string log = recover.stderr_text();
  EXPECT_NE(log.find("of " + std::to_string(on_disk) + " labels"), std::string::npos) << log;
  EXPECT_NE(log.find("checked: the data set reads back whole"), std::string::npos) << log;
  Process inspect("teleop-dataset", {"inspect", dir});
  EXPECT_EQ(inspect.wait(scaled(10s)), 0) << inspect.stderr_text();
  // The scripted glove's mark was in dataset.yaml before the kill and survives the recovery.
  EXPECT_NE(inspect.stdout_text().find("  SIMULATED\n"), std::string::npos) << inspect.stdout_text();
  Process again("teleop-dataset", {"recover", dir});
  EXPECT_EQ(again.wait(scaled(10s)), 1);
  EXPECT_NE(again.stderr_text().find("nothing to recover"), std::string::npos)
      << again.stderr_text();
}

TEST(LabWorkflow, TwoCollectorsOnOneDomainStopEachOther) {
  // A scripted operator would follow both collectors' prompts: without a terminal each ends.
  TestDomain domain;
  const std::vector<std::string> common{"--hand", "none", "--domain", domain.str(), "--direct-pairs", "2"};
  std::vector<std::string> a{"--out", temp_path("first"), "--operator", "a"}, b{"--out", temp_path("second"), "--operator", "b"};
  a.insert(a.end(), common.begin(), common.end());
  b.insert(b.end(), common.begin(), common.end());
  Process first("teleop-collect", a);
  Process second("teleop-collect", b);
  // The first to discover the other ends, saying why. The other ends too if it discovered the
  // first before it went; discovery need not be symmetric, so it may instead find itself
  // alone and go on, waiting for a glove: never two collectors prompting at once.
  ASSERT_TRUE(eventually([&] { return !first.running() || !second.running(); }, 20s))
      << first.stderr_text() << second.stderr_text();
  int ended = 0;
  for (Process* p : {&first, &second}) {
    if (p->running()) continue;
    ++ended;
    EXPECT_TRUE(p->wait(1s).has_value());
    EXPECT_NE(p->stderr_text().find("1 other teleop-collect prompting on teleop/collect/prompt"),
              std::string::npos)
        << p->stderr_text();
  }
  EXPECT_GE(ended, 1);
  for (Process* p : {&first, &second}) {
    if (p->running()) {
      EXPECT_TRUE(p->stop(10s).has_value()) << p->stderr_text();
    }
  }
}

TEST(LabWorkflow, TheCollectorRefusesAnExistingDataSetAndAGloveOfAnotherModel) {
  TestDomain domain;
  const std::string dir = temp_path("taken");
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/glove.csv") << "x\n";
  Process taken("teleop-collect", {"--out", dir, "--operator", "x", "--hand", "none",
                                   "--domain", domain.str()});
  EXPECT_EQ(taken.wait(scaled(10s)), 2);
  EXPECT_NE(taken.stderr_text().find("--out: got '" + dir + "', expected a folder that does not "
                                     "exist yet, or is empty"),
            std::string::npos)
      << taken.stderr_text();
  Process bad_name("teleop-collect", {"--out", temp_path("n"), "--operator", "a b", "--hand",
                                      "none", "--domain", domain.str()});
  EXPECT_EQ(bad_name.wait(scaled(10s)), 2);
  EXPECT_NE(bad_name.stderr_text().find("--operator: got 'a b'"), std::string::npos)
      << bad_name.stderr_text();

  Process nothing("teleop-collect", {"--out", temp_path("nothing"), "--operator", "x", "--hand",
                                     "none", "--domain", domain.str(), "--classifier-repetitions",
                                     "0", "--progress-repetitions", "0", "--direct-pairs", "0"});
  EXPECT_EQ(nothing.wait(scaled(10s)), 2);
  EXPECT_NE(nothing.stderr_text().find("got 0, 0 and 0, expected at least one step to collect"),
            std::string::npos)
      << nothing.stderr_text();
  EXPECT_FALSE(std::filesystem::exists(temp_path("nothing")));
  Process cyber_collect("teleop-glove", {"--script", "collect", "--duration", "1", "--domain",
                                         domain.str()});
  EXPECT_EQ(cyber_collect.wait(scaled(10s)), 2);
  EXPECT_NE(cyber_collect.stderr_text().find("--operator gesture"), std::string::npos)
      << cyber_collect.stderr_text();

  // A CyberGlove (22 raw counts) where 20 joint angles are needed: nothing is labelled, the
  // collector says why and, with nobody at a terminal to resume, ends; the data set it leaves
  // is complete (nothing half-written) and refused by the readers for its missing labels.
  const std::string out = temp_path("wrong_glove");
  Process collect("teleop-collect", {"--out", out, "--operator", "x", "--hand", "none",
                                     "--domain", domain.str()});
  Process glove("teleop-glove", {"--domain", domain.str(), "--duration", "20"});
  const auto code = collect.wait(scaled(30s));
  EXPECT_EQ(code, 1) << collect.stderr_text();
  const std::string log = collect.stderr_text();
  EXPECT_NE(log.find("not recorded: a glove sample from"), std::string::npos) << log;
  EXPECT_NE(log.find("of model cyberglove_raw22 with 22 values: this data set needs "
                     "joint_angles20"),
            std::string::npos)
      << log;
  EXPECT_NE(log.find("kept 0 of"), std::string::npos) << log;
  EXPECT_NE(slurp(out + "/dataset.yaml").find("status: complete"), std::string::npos);
  EXPECT_NE(slurp(out + "/manifest.yaml").find("status: complete"), std::string::npos);
  // No sample was recorded, so nothing marks it SIMULATED (the mark is the recorded samples').
  EXPECT_EQ(slurp(out + "/dataset.yaml").find("SIMULATED"), std::string::npos);
  (void)glove.stop(scaled(5s));
}

}  // namespace
}  // namespace teleop::testing
