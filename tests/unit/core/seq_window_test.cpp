// SeqWindow: each sequence number counted once, in order, out of order, across restarts of
// the stream, in fixed memory.

#include "teleop/core/seq_window.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <random>
#include <set>
#include <vector>

namespace teleop {
namespace {

TEST(SeqWindow, CountsEachNumberOnceWhenRepeated) {
  SeqWindow w;
  EXPECT_TRUE(w.first_seen(5, 500));
  EXPECT_FALSE(w.first_seen(5, 500));
  EXPECT_FALSE(w.first_seen(5, 500));
  EXPECT_TRUE(w.first_seen(6, 600));
  EXPECT_FALSE(w.first_seen(6, 600));
}

TEST(SeqWindow, CountsGapsAndLateNumbersInsideTheWindowOnce) {
  SeqWindow w;
  EXPECT_TRUE(w.first_seen(10, 10));
  EXPECT_TRUE(w.first_seen(14, 14));
  EXPECT_TRUE(w.first_seen(12, 12));  // late, never seen
  EXPECT_FALSE(w.first_seen(12, 12));
  EXPECT_FALSE(w.first_seen(10, 10));
  EXPECT_TRUE(w.first_seen(11, 11));
}

TEST(SeqWindow, MatchesAnExactSetOnSeededShuffledRepeatedStreams) {
  std::mt19937_64 rng(42);
  SeqWindow w;
  std::set<std::uint64_t> seen;
  std::uint64_t next = 0, counted = 0;
  for (int i = 0; i < 200'000; ++i) {
    // Mostly the next number or a repeat of a recent one, sometimes one up to 1000 back.
    const auto r = rng() % 10;
    std::uint64_t seq = next;
    if (r < 6) {
      seq = next++;
    } else if (r < 9) {
      seq = next > 0 ? next - 1 : 0;
    } else if (next > 0) {
      seq = next - 1 - rng() % std::min<std::uint64_t>(next, 1000);
    }
    const bool first = w.first_seen(seq, static_cast<std::int64_t>(seq) * 1000);
    EXPECT_EQ(first, seen.insert(seq).second) << "seq " << seq << " at " << i;
    counted += first;
  }
  EXPECT_EQ(counted, seen.size());
  EXPECT_EQ(w.too_old(), 0u);
  EXPECT_EQ(w.restarts(), 0u);
}

TEST(SeqWindow, CountsANewStreamAfterItsPublisherRestarts) {
  SeqWindow w;
  for (std::uint64_t s = 0; s < 100; ++s)
    EXPECT_TRUE(w.first_seen(s, 1000 + static_cast<std::int64_t>(s)));
  // The mapper restarts: its numbers start again at 0, from newer operator samples.
  EXPECT_TRUE(w.first_seen(0, 5000));
  EXPECT_FALSE(w.first_seen(0, 5000));
  EXPECT_TRUE(w.first_seen(1, 5001));
  EXPECT_EQ(w.restarts(), 1u);
  // A late state of the old stream is not a new command.
  EXPECT_FALSE(w.first_seen(99, 1099));
}

TEST(SeqWindow, DoesNotCountANumberOlderThanTheWindow) {
  SeqWindow w;
  EXPECT_TRUE(w.first_seen(0, 0));
  EXPECT_TRUE(w.first_seen(SeqWindow::kWindow + 10, 10'000));
  EXPECT_FALSE(w.first_seen(5, 5));
  EXPECT_EQ(w.too_old(), 1u);
  // A jump beyond the window forgets everything behind it.
  EXPECT_TRUE(w.first_seen(SeqWindow::kWindow + 9, 9'999));
}

TEST(SeqWindow, KeepsItsSizeFixed) {
  // The whole state is the object: no allocation however many numbers pass.
  static_assert(sizeof(SeqWindow) <= SeqWindow::kWindow / 8 + 64);
  SeqWindow w;
  std::uint64_t counted = 0;
  for (std::uint64_t s = 0; s < 5'000'000; ++s) {
    counted += w.first_seen(s, static_cast<std::int64_t>(s));
    counted += w.first_seen(s, static_cast<std::int64_t>(s));  // each state twice
  }
  EXPECT_EQ(counted, 5'000'000u);
}

}  // namespace
}  // namespace teleop
