// teleop-monitor keeps bounded memory however many samples it sees: its resident set grows
// no more over the second half of a long flood of hand states than over nothing at all.
// Each state carries a new applied command (the worst case for "count each applied command
// once") and a latency; before the statistics were bounded, every one of them was kept (about
// 50 bytes a state: 5 MB over 100 000 states).

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cstdio>
#include <fstream>
#include <string>

#include "support/process.hpp"
#include "support/sanitizers.hpp"
#include "teleop/core/time.hpp"
#include "teleop/dds/participant.hpp"

namespace teleop::testing {
namespace {

using namespace std::chrono_literals;

/// VmRSS of `pid` in kB, from /proc; 0 when it cannot be read.
long rss_kb(pid_t pid) {
  std::ifstream f("/proc/" + std::to_string(pid) + "/status");
  std::string key;
  while (f >> key) {
    if (key == "VmRSS:") {
      long kb = 0;
      f >> kb;
      return kb;
    }
    f.ignore(1 << 12, '\n');
  }
  return 0;
}

TEST(MonitorMemory, StaysFlatOverHundredsOfThousandsOfAppliedCommands) {
#if defined(TELEOP_TEST_UNDER_ASAN)
  // AddressSanitizer keeps freed memory in a quarantine (up to 256 MB) and its allocator
  // never returns it, so RSS grows with every allocation whatever the monitor keeps; the
  // bound is checked in the normal build (deploy/test.sh's first pass).
  GTEST_SKIP() << "RSS is not the monitor's under AddressSanitizer (its quarantine grows it)";
#endif
  TestDomain domain;
  dds::Participant participant({domain.id(), "", "monitor-memory-test"});
  dds::Writer<HandStatePubSubType> writer(participant, dds::kHandState);
  const std::string report = temp_path("report.json");
  Process monitor(bin_dir() + "/teleop-monitor", {"--domain", domain.str(), "--report", report});
  ASSERT_TRUE(eventually([&] { return writer.matched() >= 1; }, 20s)) << monitor.stderr_text();

  HandState s;
  s.header().source("hand-server@memory-test");
  s.status(HAND_OK);
  s.joints(std::vector<double>(13, 0.1));
  std::uint64_t seq = 0;
  // Publishes `n` states, each applying a new command, at about 10 kHz (the writer keeps
  // the last 20: unpaced, it would overwrite most of what the monitor has not read yet).
  const auto flood = [&](std::uint64_t n) {
    const std::int64_t w0 = monotonic_ns();
    for (std::uint64_t i = 0; i < n; ++i, ++seq) {
      s.header().seq(seq);
      s.header().stamp_ns(realtime_ns());
      s.header().origin_stamp_ns(realtime_ns() - 1'000'000);
      s.applied_command_seq(seq);
      ASSERT_TRUE(writer.write(s));
      if (i % 10 == 9) std::this_thread::sleep_for(1ms);  // not a wait: the flood's 10 kHz
    }
    // The monitor has taken what it got (an acknowledged sample was read by its listener).
    const std::int64_t t0 = monotonic_ns();
    ASSERT_TRUE(writer.wait_for_acknowledgments(scaled(10s).count() * kNsPerMs))
        << "the monitor did not acknowledge the flood's last states";
    std::printf("flood of %llu: written in %.1f s, acknowledged %.0f ms later\n",
                static_cast<unsigned long long>(n), static_cast<double>(t0 - w0) * 1e-9,
                static_cast<double>(monotonic_ns() - t0) * 1e-6);
  };
  constexpr std::uint64_t kHalf = 100'000;
  flood(20'000);  // warm-up: the middleware's pools and the monitor's maps settle
  const long before = rss_kb(monitor.pid());
  flood(kHalf);
  const long middle = rss_kb(monitor.pid());
  flood(kHalf);
  const long after = rss_kb(monitor.pid());
  ASSERT_GT(before, 0);
  ASSERT_TRUE(monitor.running()) << monitor.stderr_text();
  EXPECT_EQ(monitor.stop(10s, SIGINT), 0) << monitor.stderr_text();
  std::ifstream f(report);
  const auto r = nlohmann::json::parse(f);
  std::uint64_t received = 0;
  for (const auto& t : r["topics"]) {
    if (t["topic"] == dds::kHandState.name) received = t["samples"].get<std::uint64_t>();
  }
  // Most states reached the monitor (so the growth below is over about kHalf each).
  EXPECT_GE(received, seq * 8 / 10) << "of " << seq;
  // 1 MB over 100 000 states: 10 bytes a state, a fifth of keeping each (generous for the
  // middleware's own growth).
  EXPECT_LT(after - middle, 1024) << "RSS kB: " << before << " -> " << middle << " -> " << after;
  EXPECT_LT(middle - before, 1024) << "RSS kB: " << before << " -> " << middle << " -> " << after;
}

}  // namespace
}  // namespace teleop::testing
