// Sessions end to end over real Fast DDS: record, replay, record again and compare; kill a
// recorder with SIGKILL and read what it left; damage is reported with file and line; and a
// user's calibration from the synthetic operator, live and from a recorded session.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "support/process.hpp"
#include "support/recorded.hpp"
#include "teleop/config/mapping_config.hpp"
#include "teleop/session/session.hpp"
#include "teleop/synthetic/synthetic_calibration.hpp"

namespace teleop::testing {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

std::string bin(const std::string& name) { return bin_dir() + "/" + name; }

/// Records `topics` into a fresh folder while `publisher` runs to its end.
std::string record_while(const TestDomain& domain, const std::string& name,
                         std::vector<std::string> publisher_args, const std::string& topics,
                         const std::string& executable = "teleop-glove") {
  const std::string dir = temp_path(name);
  Process recorder(bin("teleop-record"), {"--domain", domain.str(), "--out", dir, "--topics",
                                          topics, "--config", fast_flush_config()});
  EXPECT_TRUE(eventually([&] { return fs::exists(dir + "/manifest.yaml"); }, 10s));
  publisher_args.insert(publisher_args.end(), {"--domain", domain.str(), "--wait-readers", "1"});
  Process publisher(bin(executable), publisher_args);
  EXPECT_EQ(publisher.wait(60s), 0) << publisher.stderr_text();
  // The publisher's last sample is on the disk.
  const auto published = published_samples(publisher.stderr_text());
  const bool wrist = executable == "teleop-tracker";
  EXPECT_TRUE(wait_until(
      [&] {
        return published && *published > 0 &&
               (wrist ? recorded_wrist_up_to(dir, *published - 1)
                      : recorded_glove_up_to(dir, *published - 1));
      },
      5s, "the recorder's session holding the publisher's last sample (of " +
              std::to_string(published.value_or(0)) + ")"))
      << publisher.stderr_text();
  EXPECT_EQ(recorder.stop(20s), 0) << recorder.stderr_text();
  return dir;
}

TEST(Session, RecordThenReplayReproducesEveryValueInOrderWithItsTiming) {
  // The replay is recorded on a domain of its own: on the first one, the replay's
  // --wait-readers could count the first recorder's reader, not yet forgotten by discovery,
  // and start before the second recorder matched (seen on a loaded machine: 197 of 200).
  TestDomain domain, second;
  const std::string original =
      record_while(domain, "original", {"--duration", "3", "--rate", "100"}, "glove");
  const auto a = session::read_glove(original);
  ASSERT_GT(a.size(), 150u);
  const std::string replayed =
      record_while(second, "replayed", {"--source", "replay", original}, "teleop/glove");
  const auto b = session::read_glove(replayed);
  // Every sample the replay published arrived (reliable QoS, the recorder matched first).
  ASSERT_EQ(b.size(), a.size());
  double worst_ms = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(b[i].values, a[i].values) << "sample " << i;
    ASSERT_EQ(b[i].performed, a[i].performed);
    EXPECT_EQ(b[i].header.seq, i);  // the replay's own numbering, in order
    const double due = static_cast<double>(a[i].header.stamp_ns - a[0].header.stamp_ns);
    const double got = static_cast<double>(b[i].header.stamp_ns - b[0].header.stamp_ns);
    worst_ms = std::max(worst_ms, std::abs(got - due) * 1e-6);
  }
  // Generous: the replay keeps the original timeline without drifting (a loaded CI machine
  // may delay single samples; nothing accumulates).
  EXPECT_LT(worst_ms, 250.0);
}

TEST(Session, ReplayAtDoubleSpeedTakesHalfTheTime) {
  TestDomain domain, second;  // as above: the replay recorded on a domain of its own
  const std::string original =
      record_while(domain, "original", {"--duration", "2", "--rate", "100"}, "glove");
  const auto a = session::read_glove(original);
  const std::string fast = record_while(
      second, "fast", {"--source", "replay", original, "--speed", "2"}, "glove");
  const auto b = session::read_glove(fast);
  ASSERT_EQ(b.size(), a.size());
  const double span_a = static_cast<double>(a.back().header.stamp_ns - a.front().header.stamp_ns);
  const double span_b = static_cast<double>(b.back().header.stamp_ns - b.front().header.stamp_ns);
  EXPECT_NEAR(span_b / span_a, 0.5, 0.1);
}

TEST(Session, TheTrackerReplaysARecordedSessionsWristSamples) {
  TestDomain domain;
  const std::string original = record_while(
      domain, "wrist", {"--duration", "2", "--rate", "100"}, "wrist", "teleop-tracker");
  const auto a = session::read_wrist(original);
  ASSERT_GT(a.size(), 100u);
  const std::string replayed = record_while(
      domain, "wrist-replayed", {"--replay", original, "--speed", "2"}, "wrist", "teleop-tracker");
  const auto b = session::read_wrist(replayed);
  ASSERT_EQ(b.size(), a.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(b[i].position, a[i].position) << "sample " << i;
    ASSERT_EQ(b[i].orientation, a[i].orientation);
    ASSERT_EQ(b[i].deadman, a[i].deadman);
  }
}

TEST(Recorder, TakesATopicWithoutItsTeleopPrefixAndRefusesAWrongNameListingTheValidOnes) {
  TestDomain domain;
  const std::string dir = temp_path("alias");
  Process recorder(bin("teleop-record"), {"--domain", domain.str(), "--out", dir, "--topics",
                                          "hand/command", "--duration", "0.3"});
  ASSERT_EQ(recorder.wait(30s), 0) << recorder.stderr_text();
  const auto report = session::inspect(dir);
  ASSERT_EQ(report.topics.size(), 1u);
  EXPECT_EQ(report.topics[0].id, session::TopicId::kHandCommand);

  Process wrong(bin("teleop-record"), {"--domain", domain.str(), "--out", temp_path("wrong"),
                                       "--topics", "hand/commands"});
  EXPECT_EQ(wrong.wait(30s), 2);
  const std::string err = wrong.stderr_text();
  EXPECT_NE(err.find("hand/commands"), std::string::npos) << err;
  for (const char* valid : {"teleop/glove", "teleop/hand/command (or hand/command hand_command)",
                            "teleop/arm/state (or arm/state arm_state)"}) {
    EXPECT_NE(err.find(valid), std::string::npos) << valid << " not listed: " << err;
  }
  EXPECT_FALSE(fs::exists(temp_path("wrong"))) << "a refused recorder left a folder";
}

TEST(Session, ARecorderKilledWithSigkillLeavesAReadableSession) {
  TestDomain domain;
  const std::string dir = temp_path("killed");
  Process recorder(bin("teleop-record"), {"--domain", domain.str(), "--out", dir});
  ASSERT_TRUE(eventually([&] { return fs::exists(dir + "/manifest.yaml"); }, 10s));
  Process glove(bin("teleop-glove"), {"--domain", domain.str(), "--wait-readers", "1"});
  // Let at least two flushes happen, then kill in the middle of the next second.
  ASSERT_TRUE(eventually([&] {
    std::error_code ec;
    return fs::file_size(dir + "/glove.csv", ec) > 20'000;
  }, 20s));
  std::this_thread::sleep_for(1500ms);  // not a wait: the kill comes in the middle of a second
  EXPECT_EQ(recorder.stop(5s, SIGKILL), 128 + SIGKILL);
  const auto report = session::inspect(dir);
  EXPECT_EQ(report.status, "recording");
  const auto rows = session::read_glove(dir);
  EXPECT_GT(rows.size(), 100u);
  for (std::size_t i = 1; i < rows.size(); ++i) ASSERT_GT(rows[i].header.seq, rows[i - 1].header.seq);
  // The command-line check reads it too and says it was not finished.
  Process inspect(bin("teleop-record"), {"--inspect", dir});
  EXPECT_EQ(inspect.wait(20s), 0) << inspect.stderr_text();
  EXPECT_NE(inspect.stdout_text().find("(recording)"), std::string::npos);
}

/// What a recording into a full disk left: the recorder's exit code and stderr, and a copy
/// of the session, `copy`.
struct FullDiskRun {
  std::optional<int> code;
  std::string err;
};

/// teleop-record --out MNT/NAME (with `format_args`) into a tmpfs of `size` in a private mount
/// namespace (root only) while the glove publishes at 1 kHz; the session is copied to `copy`
/// before the namespace ends. nullopt when this machine cannot make the namespace.
std::optional<FullDiskRun> record_into_full_disk(const std::string& size, const std::string& name,
                                                 std::vector<std::string> format_args,
                                                 const std::string& copy) {
  Process probe("/usr/bin/unshare", {"--mount", "true"});
  if (probe.wait(5s) != 0) return std::nullopt;
  TestDomain domain;
  const std::string mnt = temp_path("mnt");
  fs::create_directories(mnt);
  std::string formats;
  for (const auto& a : format_args) formats += " " + a;
  Process recorder("/usr/bin/unshare",
                   {"--mount", "sh", "-c",
                    "mount -t tmpfs -o size=" + size + " none \"$0\" || exit 9; \"$1\" --domain "
                    "\"$2\"" + formats + " --out \"$0/" + name + "\" --topics glove; rc=$?; "
                    "cp -r \"$0/" + name + "\" \"$3\"; exit $rc",
                    mnt, bin("teleop-record"), domain.str(), copy});
  Process glove(bin("teleop-glove"), {"--domain", domain.str(), "--rate", "1000",
                                      "--duration", "30", "--wait-readers", "1"});
  FullDiskRun run{recorder.wait(60s), recorder.stderr_text()};
  EXPECT_EQ(glove.stop(5s), 0) << glove.stderr_text();
  return run;
}

/// How many times `needle` occurs in `text`.
std::size_t occurrences(const std::string& text, const std::string& needle) {
  std::size_t n = 0;
  for (auto at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1)) ++n;
  return n;
}

/// A recorder the full disk stopped: exit 1, "recording stopped", and the write error said
/// once, naming `file` (the writer closing after the failed flush does not repeat it).
void expect_stopped_naming(const FullDiskRun& run, const std::string& file) {
  EXPECT_EQ(*run.code, 1) << run.err;
  EXPECT_NE(run.err.find("recording stopped: "), std::string::npos) << run.err;
  EXPECT_EQ(occurrences(run.err, "write failed"), 1u) << run.err;
  EXPECT_NE(run.err.find(file + ": write failed: No space left on device"), std::string::npos)
      << run.err;
}

TEST(Session, AFullDiskStopsTheRecorderNamingTheFileAndKeepsEveryWholeRow) {
  const std::string copy = temp_path("copy");
  const auto run = record_into_full_disk("256k", "s", {}, copy);
  if (!run) GTEST_SKIP() << "no mount namespace here (not root)";
  ASSERT_TRUE(run->code.has_value()) << "the recorder went on with a full disk";
  expect_stopped_naming(*run, "glove.csv");
  // Every row that reached the disk, whole, in order; the last, cut, line is not one.
  const auto rows = session::read_glove(copy);
  EXPECT_GT(rows.size(), 100u);
  for (std::size_t i = 1; i < rows.size(); ++i) ASSERT_GT(rows[i].header.seq, rows[i - 1].header.seq);
  EXPECT_EQ(session::inspect(copy).status, "recording");  // the manifest could not be finished
}

TEST(Session, AFullDiskStopsAnMcapRecordingAndKeepsItsWholeChunks) {
  // 2 MiB: a chunk is written at each flush (every second), so the samples of the chunk the
  // disk could not hold are lost, those of the earlier ones kept.
  const std::string copy = temp_path("copy.mcap");
  const auto run = record_into_full_disk("2m", "s.mcap", {"--format", "mcap"}, copy);
  if (!run) GTEST_SKIP() << "no mount namespace here (not root)";
  ASSERT_TRUE(run->code.has_value()) << "the recorder went on with a full disk";
  expect_stopped_naming(*run, "s.mcap");
  const auto rows = session::load_glove(copy).samples;
  EXPECT_GT(rows.size(), 500u);  // a whole second at least
  for (std::size_t i = 1; i < rows.size(); ++i) ASSERT_GT(rows[i].header.seq, rows[i - 1].header.seq);
}

TEST(Session, AReplayOfACorruptedFileFailsNamingFileAndLine) {
  TestDomain domain;
  const std::string dir =
      record_while(domain, "session", {"--duration", "1", "--rate", "50"}, "glove");
  const std::string path = dir + "/glove.csv";
  std::ifstream in(path);
  std::stringstream all;
  all << in.rdbuf();
  std::string text = all.str();
  std::size_t pos = 0;
  for (int l = 1; l < 6; ++l) pos = text.find('\n', pos) + 1;  // start of line 6
  text.insert(pos, "garbage,");
  std::ofstream(path, std::ios::trunc) << text;
  Process replay(bin("teleop-glove"), {"--domain", domain.str(), "--source", "replay", dir});
  EXPECT_EQ(replay.wait(20s), 1);
  EXPECT_NE(replay.stderr_text().find(path + ":6: "), std::string::npos) << replay.stderr_text();
  // teleop-map refuses it the same way and writes nothing.
  const std::string out = temp_path("commands.csv");
  Process map(bin("teleop-map"), {"--in", dir, "--out", out});
  EXPECT_EQ(map.wait(20s), 1);
  EXPECT_NE(map.stderr_text().find(path + ":6: "), std::string::npos) << map.stderr_text();
  EXPECT_FALSE(fs::exists(out));
}

/// Replaces the stamp_ns (third field) of line `line` of `path`.
void set_stamp(const std::string& path, int line, const std::string& stamp) {
  std::ifstream in(path);
  std::stringstream all;
  all << in.rdbuf();
  std::string text = all.str();
  std::size_t pos = 0;
  for (int l = 1; l < line; ++l) pos = text.find('\n', pos) + 1;
  const std::size_t a = text.find(',', text.find(',', pos) + 1) + 1;
  text.replace(a, text.find(',', a) - a, stamp);
  std::ofstream(path, std::ios::trunc) << text;
}

TEST(Session, AStampOutsideTheSessionsSpanIsRefusedByReplayInspectAndMap) {
  TestDomain domain;
  const std::string dir =
      record_while(domain, "session", {"--duration", "1", "--rate", "50"}, "glove");
  const std::string path = dir + "/glove.csv";
  set_stamp(path, 6, "9223372036854775807");
  const std::string where = path + ":6: column 'stamp_ns': got '9223372036854775807'";
  // The replay refuses it before publishing anything (it used to wait for ~230 years).
  Process replay(bin("teleop-glove"), {"--domain", domain.str(), "--source", "replay", dir});
  EXPECT_EQ(replay.wait(20s), 1);
  EXPECT_NE(replay.stderr_text().find(where), std::string::npos) << replay.stderr_text();
  Process inspect(bin("teleop-record"), {"--inspect", dir});
  EXPECT_EQ(inspect.wait(20s), 1);
  EXPECT_NE(inspect.stderr_text().find(where), std::string::npos) << inspect.stderr_text();
  const std::string out = temp_path("commands.csv");
  Process map(bin("teleop-map"), {"--in", dir, "--out", out});
  EXPECT_EQ(map.wait(20s), 1);
  EXPECT_NE(map.stderr_text().find(where), std::string::npos) << map.stderr_text();
  EXPECT_FALSE(fs::exists(out));
}

TEST(Session, TheTrackerRefusesAWristCsvWhoseStampWouldStallTheReplay) {
  TestDomain domain;
  const std::string csv = temp_path("wrist.csv");
  std::ofstream(csv) << "stamp_ns,x,y,z,qw,qx,qy,qz,deadman\n"
                        "1000,0.3,0,1,1,0,0,0,1\n"
                        "9223372036854775807,0.3,0,1,1,0,0,0,1\n";
  Process tracker(bin("teleop-tracker"), {"--domain", domain.str(), "--replay", csv});
  EXPECT_EQ(tracker.wait(20s), 1);
  EXPECT_NE(tracker.stderr_text().find(csv + ":3: column 'stamp_ns'"), std::string::npos)
      << tracker.stderr_text();
}

TEST(Session, TeleopMapMapsARecordedSessionsGloveFile) {
  TestDomain domain;
  const std::string dir =
      record_while(domain, "session", {"--duration", "1", "--rate", "100"}, "glove");
  const std::string out = temp_path("commands.csv");
  Process map(bin("teleop-map"), {"--in", dir + "/glove.csv", "--out", out});
  ASSERT_EQ(map.wait(20s), 0) << map.stderr_text();
  std::ifstream result(out);
  std::string line;
  std::size_t lines = 0;
  while (std::getline(result, line)) ++lines;
  EXPECT_EQ(lines, session::read_glove(dir).size() + 1);
}

/// Reads the calibration file's ranges through the same loader the mapper uses.
std::vector<mapping::Range> calibration_of(const std::string& path) {
  config::MappingConfig c;
  (void)config::apply_calibration_file(path, c);
  return c.joint_space.channel_ranges;
}

void expect_true_ranges(const std::string& file) {
  // The glove's synthetic calibration user (its default seed) and that user's sensors.
  const synthetic::SyntheticCalibration user({});
  const auto got = calibration_of(file);
  ASSERT_EQ(got.size(), 22u);
  for (std::size_t c = 0; c < 21; ++c) {
    EXPECT_NEAR(got[c].min, user.true_ranges()[c].min, 3.0) << "channel " << c;
    EXPECT_NEAR(got[c].max, user.true_ranges()[c].max, 3.0) << "channel " << c;
  }
  EXPECT_EQ(got[21], (mapping::Range{0.0, 255.0}));  // the still channel kept its range
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  EXPECT_NE(s.str().find("unmoved_channels: [21]"), std::string::npos) << s.str();
}

TEST(Calibrate, LiveFromTheSyntheticUserPlayingTheProtocol) {
  TestDomain domain;
  const std::string out = temp_path("alice.yaml");
  Process calibrate(bin("teleop-calibrate"),
                    {"--domain", domain.str(), "--user", "alice", "--out", out});
  Process glove(bin("teleop-glove"), {"--domain", domain.str(), "--script", "calibration",
                                      "--wait-readers", "1", "--duration", "25"});
  ASSERT_EQ(calibrate.wait(60s), 0) << calibrate.stderr_text();
  EXPECT_NE(calibrate.stdout_text().find("barely moved: 21"), std::string::npos)
      << calibrate.stdout_text();
  expect_true_ranges(out);
}

TEST(Calibrate, FromARecordedSession) {
  TestDomain domain;
  const std::string dir = record_while(
      domain, "calibration", {"--script", "calibration", "--duration", "18"}, "glove");
  const std::string out = temp_path("bob.yaml");
  Process calibrate(bin("teleop-calibrate"), {"--user", "bob", "--from", dir, "--out", out});
  ASSERT_EQ(calibrate.wait(30s), 0) << calibrate.stderr_text();
  expect_true_ranges(out);
}

TEST(Calibrate, GivesUpClearlyWhenNoGloveIsPublishing) {
  TestDomain domain;
  const std::string out = temp_path("nobody.yaml");
  Process calibrate(bin("teleop-calibrate"), {"--domain", domain.str(), "--user", "nobody",
                                              "--out", out, "--wait", "1"});
  EXPECT_EQ(calibrate.wait(30s), 1);
  EXPECT_NE(calibrate.stderr_text().find("no sample on teleop/glove within 1 s"),
            std::string::npos)
      << calibrate.stderr_text();
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace teleop::testing
