#pragma once
// The recording that the MCAP integration tests read: three teleop-record processes on one
// test domain while a synthetic glove and tracker publish 4 s at 100 Hz: a CSV session (the
// reference: what the DDS readers received, through the project's CSV writer and reader), an
// MCAP session stopped cleanly, and an MCAP file whose recorder is SIGKILLed midway.

#include <gtest/gtest.h>
#include <signal.h>

#include <filesystem>
#include <string>
#include <thread>

#include "support/process.hpp"
#include "support/recorded.hpp"
#include "teleop/session/mcap_session.hpp"

namespace teleop::testing {

struct McapRecording {
  std::string csv_dir;  // a CSV session folder
  std::string clean;    // a session folder holding session.mcap, stopped with SIGTERM
  std::string killed;   // killed.mcap, its recorder SIGKILLed
};

/// Two recorders of the same publishers hold the same samples but for the publishers' last
/// few: a sample lost on its way to one reader is repaired by a reliable writer while it
/// lives, and the publishers exit at their end (seen here: 399 wrist samples in one file, 398
/// in the other; on a loaded machine, 11 of the two topics together, so 0.1 s at 100 Hz a
/// topic is allowed). Compared in order, the shorter file must be a prefix of the longer.
inline constexpr std::size_t kLastSamplesMayDiffer = 10;

inline McapRecording record_csv_and_mcap(const TestDomain& domain) {
  using namespace std::chrono_literals;
  namespace fs = std::filesystem;
  const auto bin = [](const std::string& name) { return bin_dir() + "/" + name; };
  McapRecording r{temp_path("csv"), temp_path("clean"), temp_path("killed.mcap")};
  const std::vector<std::string> common{"--domain", domain.str(), "--topics", "glove,wrist"};
  auto args = [&](std::vector<std::string> more) {
    more.insert(more.end(), common.begin(), common.end());
    return more;
  };
  Process csv(bin("teleop-record"), args({"--out", r.csv_dir, "--config", fast_flush_config()}));
  Process clean(bin("teleop-record"),
                args({"--format", "mcap", "--out", r.clean, "--config", fast_flush_config()}));
  Process killed(bin("teleop-record"), args({"--format", "mcap", "--out", r.killed}));
  EXPECT_TRUE(eventually(
      [&] {
        return fs::exists(r.csv_dir + "/manifest.yaml") && fs::exists(r.clean + "/session.mcap") &&
               fs::exists(r.killed);
      },
      10s));
  const std::vector<std::string> publish{"--domain", domain.str(), "--duration",     "4",
                                         "--rate",   "100",        "--wait-readers", "3"};
  Process glove(bin("teleop-glove"), publish);
  Process tracker(bin("teleop-tracker"), publish);
  // More than a second of both topics on disk (the tracker may start later than the glove),
  // then a kill in the middle of the next second.
  EXPECT_TRUE(eventually(
      [&] {
        try {
          return session::load_glove_mcap(r.killed).samples.size() > 120 &&
                 session::load_wrist_mcap(r.killed).samples.size() > 120;
        } catch (const std::exception&) {
          return false;  // not yet a file with both channels
        }
      },
      30s));
  std::this_thread::sleep_for(500ms);  // not a wait: the kill comes midway, 0.5 s later
  EXPECT_EQ(killed.stop(5s, SIGKILL), 128 + SIGKILL);
  EXPECT_EQ(glove.wait(60s), 0) << glove.stderr_text();
  EXPECT_EQ(tracker.wait(60s), 0) << tracker.stderr_text();
  // Both recorders hold what the publishers published but for the last few (above).
  const std::size_t gloves = published_samples(glove.stderr_text()).value_or(0);
  const std::size_t wrists = published_samples(tracker.stderr_text()).value_or(0);
  EXPECT_TRUE(wait_until(
      [&] {
        for (const std::string& path : {r.csv_dir, r.clean + "/session.mcap"}) {
          if (recorded_gloves(path) + kLastSamplesMayDiffer < gloves ||
              recorded_wrists(path) + kLastSamplesMayDiffer < wrists)
            return false;
        }
        return true;
      },
      5s, "both recorders holding the " + std::to_string(gloves) + " glove and " +
              std::to_string(wrists) + " wrist samples published, but for the last few"));
  EXPECT_EQ(csv.stop(20s), 0) << csv.stderr_text();
  EXPECT_EQ(clean.stop(20s), 0) << clean.stderr_text();
  return r;
}

}  // namespace teleop::testing
