// MCAP sessions end to end over real Fast DDS (docs/foxglove.md): teleop-record --format mcap
// beside a CSV recorder on the same domain; the MCAP files read back (the project's reader) as
// the CSV session shows the samples, a SIGKILLed recording up to its last flush; the glove
// replays an MCAP session; --inspect reads both.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "support/mcap_recording.hpp"
#include "support/process.hpp"
#include "teleop/session/mcap_session.hpp"
#include "teleop/session/session.hpp"

namespace teleop::testing {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

std::string bin(const std::string& name) { return bin_dir() + "/" + name; }

void expect_same(const session::RecordedHeader& a, const session::RecordedHeader& b,
                 std::size_t i) {
  EXPECT_EQ(a.seq, b.seq) << i;
  EXPECT_EQ(a.stamp_ns, b.stamp_ns) << i;
  EXPECT_EQ(a.origin_stamp_ns, b.origin_stamp_ns) << i;
  EXPECT_EQ(a.source, b.source) << i;
}

/// `mcap` and `csv` hold the same samples in the same order, the shorter as a prefix of the
/// longer: `mcap` may end earlier (a killed recorder) or by kLastSamplesMayDiffer later.
void expect_glove_prefix(const std::vector<session::RecordedGlove>& mcap,
                         const std::vector<session::RecordedGlove>& csv) {
  ASSERT_LE(mcap.size(), csv.size() + kLastSamplesMayDiffer);
  for (std::size_t i = 0; i < std::min(mcap.size(), csv.size()); ++i) {
    expect_same(mcap[i].header, csv[i].header, i);
    ASSERT_EQ(mcap[i].values, csv[i].values) << i;
    ASSERT_EQ(mcap[i].model, csv[i].model) << i;
    ASSERT_EQ(mcap[i].performed, csv[i].performed) << i;
  }
}

void expect_wrist_prefix(const std::vector<session::RecordedWrist>& mcap,
                         const std::vector<session::RecordedWrist>& csv) {
  ASSERT_LE(mcap.size(), csv.size() + kLastSamplesMayDiffer);
  for (std::size_t i = 0; i < std::min(mcap.size(), csv.size()); ++i) {
    expect_same(mcap[i].header, csv[i].header, i);
    ASSERT_EQ(mcap[i].position, csv[i].position) << i;
    ASSERT_EQ(mcap[i].orientation, csv[i].orientation) << i;
    ASSERT_EQ(mcap[i].deadman, csv[i].deadman) << i;
  }
}

TEST(Mcap, RecordingsReadBackAsTheCsvSessionShowsThemAndAKilledOneUpToItsLastFlush) {
  TestDomain domain;
  const McapRecording r = record_csv_and_mcap(domain);
  const auto csv_gloves = session::read_glove(r.csv_dir);
  const auto csv_wrists = session::read_wrist(r.csv_dir);
  ASSERT_GT(csv_gloves.size(), 300U);
  ASSERT_GT(csv_wrists.size(), 300U);

  // The clean recording: every sample, as the CSV recorder received it.
  const auto gloves = session::load_glove(r.clean);  // the folder: its session.mcap
  EXPECT_EQ(gloves.path, r.clean + "/session.mcap");
  EXPECT_TRUE(gloves.warnings.empty()) << gloves.warnings.front();
  ASSERT_GE(gloves.samples.size() + kLastSamplesMayDiffer, csv_gloves.size());
  expect_glove_prefix(gloves.samples, csv_gloves);
  const auto wrists = session::read_wrist(r.clean + "/session.mcap");
  ASSERT_GE(wrists.size() + kLastSamplesMayDiffer, csv_wrists.size());
  expect_wrist_prefix(wrists, csv_wrists);

  // The killed one: a prefix of both topics, up to its last flush, and the reader says so.
  const auto killed = session::load_glove(r.killed);
  ASSERT_FALSE(killed.warnings.empty());
  // Killed between two flushes (ends after a whole record) or, rarely, inside one write.
  EXPECT_EQ(killed.warnings.back().rfind(r.killed + ": ", 0), 0U) << killed.warnings.back();
  EXPECT_NE(killed.warnings.back().find(" messages"), std::string::npos) << killed.warnings.back();
  EXPECT_GT(killed.samples.size(), 100U);
  EXPECT_LT(killed.samples.size(), gloves.samples.size());
  expect_glove_prefix(killed.samples, csv_gloves);
  const auto killed_wrists = session::read_wrist(r.killed);
  EXPECT_GT(killed_wrists.size(), 100U);
  expect_wrist_prefix(killed_wrists, csv_wrists);

  // The command-line check: complete with the CSV session's counts, or not finished.
  const session::SessionReport clean_report = session::inspect_mcap(r.clean + "/session.mcap");
  EXPECT_EQ(clean_report.status, "complete");
  ASSERT_EQ(clean_report.topics.size(), 2U);
  EXPECT_EQ(clean_report.topics[0].samples, gloves.samples.size());
  EXPECT_EQ(clean_report.topics[1].samples, wrists.size());
  EXPECT_EQ(clean_report.topics[0].lost, 0U);
  Process inspect_clean(bin("teleop-record"), {"--inspect", r.clean});
  EXPECT_EQ(inspect_clean.wait(20s), 0) << inspect_clean.stderr_text();
  EXPECT_NE(inspect_clean.stdout_text().find("(complete)"), std::string::npos);
  EXPECT_NE(inspect_clean.stdout_text().find(std::to_string(gloves.samples.size())),
            std::string::npos)
      << inspect_clean.stdout_text();
  // --reindex copies it into a closed, indexed file of the same samples.
  const std::string reindexed = temp_path("reindexed.mcap");
  Process copy(bin("teleop-record"), {"--reindex", r.killed, "--out", reindexed});
  EXPECT_EQ(copy.wait(20s), 0) << copy.stderr_text();
  const auto fixed = session::load_glove(reindexed);
  EXPECT_TRUE(fixed.warnings.empty()) << fixed.warnings.front();
  ASSERT_EQ(fixed.samples.size(), killed.samples.size());
  expect_glove_prefix(fixed.samples, csv_gloves);
  // The copy is closed and indexed, yet the recording it holds never finished.
  Process inspect_fixed(bin("teleop-record"), {"--inspect", reindexed});
  EXPECT_EQ(inspect_fixed.wait(20s), 0) << inspect_fixed.stderr_text();
  EXPECT_NE(inspect_fixed.stdout_text().find("(recording)"), std::string::npos)
      << inspect_fixed.stdout_text();
  EXPECT_EQ(inspect_fixed.stdout_text().find("(complete)"), std::string::npos)
      << inspect_fixed.stdout_text();
  Process inspect_killed(bin("teleop-record"), {"--inspect", r.killed});
  EXPECT_EQ(inspect_killed.wait(20s), 0) << inspect_killed.stderr_text();
  EXPECT_NE(inspect_killed.stdout_text().find("(recording)"), std::string::npos);
  EXPECT_NE(inspect_killed.stderr_text().find("not closed"), std::string::npos)
      << inspect_killed.stderr_text();
}

TEST(Mcap, TheGloveReplaysAnMcapSessionValueForValue) {
  TestDomain domain, second;  // the replay recorded on a domain of its own (session_test.cpp)
  const std::string original = temp_path("original.mcap");
  {
    Process recorder(bin("teleop-record"), {"--domain", domain.str(), "--format", "mcap", "--out",
                                            original, "--topics", "glove", "--config",
                                            fast_flush_config()});
    ASSERT_TRUE(eventually([&] { return fs::exists(original); }, 10s));
    Process glove(bin("teleop-glove"), {"--domain", domain.str(), "--duration", "2", "--rate",
                                        "100", "--wait-readers", "1"});
    EXPECT_EQ(glove.wait(60s), 0) << glove.stderr_text();
    // Still a fixed wait: an MCAP file being written shows its last messages only at its next
    // chunk (a loaded machine's run stayed at 193 of 200 on the disk), so there is no condition
    // to read until the recorder closes it.
    std::this_thread::sleep_for(scaled(300ms));
    EXPECT_EQ(recorder.stop(20s), 0) << recorder.stderr_text();
  }
  const auto a = session::read_glove(original);
  ASSERT_GT(a.size(), 150U);
  const std::string replayed = temp_path("replayed");
  Process recorder(bin("teleop-record"), {"--domain", second.str(), "--out", replayed, "--topics",
                                          "glove", "--config", fast_flush_config()});
  ASSERT_TRUE(eventually([&] { return fs::exists(replayed + "/manifest.yaml"); }, 10s));
  Process replay(bin("teleop-glove"),
                 {"--domain", second.str(), "--source", "replay", original, "--wait-readers", "1"});
  EXPECT_EQ(replay.wait(60s), 0) << replay.stderr_text();
  EXPECT_NE(replay.stderr_text().find("replay of " + original), std::string::npos)
      << replay.stderr_text();
  // The replay exits once the recorder acknowledged its samples; they are on the disk too.
  EXPECT_TRUE(wait_until([&] { return recorded_gloves(replayed) >= a.size(); }, 5s,
                         "the replay's recording holding the original's samples"));
  EXPECT_EQ(recorder.stop(20s), 0) << recorder.stderr_text();
  const auto b = session::read_glove(replayed);
  ASSERT_EQ(b.size(), a.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(b[i].values, a[i].values) << i;
    ASSERT_EQ(b[i].performed, a[i].performed) << i;
  }
  const double span_a = static_cast<double>(a.back().header.stamp_ns - a.front().header.stamp_ns);
  const double span_b = static_cast<double>(b.back().header.stamp_ns - b.front().header.stamp_ns);
  EXPECT_NEAR(span_b / span_a, 1.0, 0.1);  // the recorded timeline
}

TEST(Mcap, TheRecorderRefusesAnExistingFileAndAnUnknownFormat) {
  TestDomain domain;
  const std::string file = temp_path("exists.mcap");
  { std::ofstream(file) << "x"; }
  Process exists(bin("teleop-record"),
                 {"--domain", domain.str(), "--format", "mcap", "--out", file});
  EXPECT_EQ(exists.wait(20s), 1);
  EXPECT_NE(exists.stderr_text().find(file), std::string::npos) << exists.stderr_text();
  EXPECT_EQ(slurp(file), "x");
  Process unknown(bin("teleop-record"), {"--format", "json", "--out", temp_path("j")});
  EXPECT_EQ(unknown.wait(20s), 2);
  Process both(bin("teleop-record"), {"--format", "mcap", "--inspect", file});
  EXPECT_EQ(both.wait(20s), 2);
  Process reindex_format(bin("teleop-record"),
                         {"--reindex", file, "--format", "mcap", "--out", temp_path("r.mcap")});
  EXPECT_EQ(reindex_format.wait(20s), 2);
  Process reindex_junk(bin("teleop-record"), {"--reindex", file, "--out", temp_path("r.mcap")});
  EXPECT_EQ(reindex_junk.wait(20s), 1);
  EXPECT_NE(reindex_junk.stderr_text().find(file + ": 1 bytes, shorter than the MCAP magic"),
            std::string::npos)
      << reindex_junk.stderr_text();
  EXPECT_FALSE(fs::exists(temp_path("r.mcap")));
  // Not an MCAP file, named as one: --inspect says what it is.
  Process inspect(bin("teleop-record"), {"--inspect", file});
  EXPECT_NE(inspect.wait(20s), 0);
}

}  // namespace
}  // namespace teleop::testing
