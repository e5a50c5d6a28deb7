// WriterFollower: which writer a reader follows, the others matched, and the hand-overs.
// (The DDS side, exclusive ownership between real processes: tests/integration/ownership_test.cpp.)

#include "teleop/dds/ownership.hpp"

#include <gtest/gtest.h>

namespace teleop::dds {
namespace {

WriterId id(std::uint8_t prefix, std::uint8_t entity) {
  WriterId w{};
  w[0] = 0x01;
  w[1] = 0x0f;
  w[11] = prefix;
  w[15] = entity;
  return w;
}

TEST(WriterId, PrintsLikeFastDds) {
  EXPECT_EQ(to_string(id(0xab, 3)), "01.0f.00.00.00.00.00.00.00.00.00.ab|0.0.0.3");
  EXPECT_EQ(to_string(WriterId{}), "none");
}

TEST(WriterFollower, FollowsTheWriterOfTheDeliveredSamplesAndListsTheOthers) {
  WriterFollower f("teleop/hand/command", true);
  EXPECT_TRUE(f.exclusive());
  FollowedWriter s = f.snapshot();
  EXPECT_TRUE(s.writer.empty());
  EXPECT_EQ(s.writers, 0);

  f.matched(id(1, 3), true);
  f.matched(id(2, 3), true);
  f.matched(id(2, 3), true);  // a repeated match is one writer
  EXPECT_TRUE(f.delivered(id(2, 3), "mapper-joint", 0));
  EXPECT_TRUE(f.delivered(id(2, 3), "mapper-joint", 10));
  s = f.snapshot();
  EXPECT_EQ(s.writer, to_string(id(2, 3)));
  EXPECT_EQ(s.source, "mapper-joint");
  EXPECT_EQ(s.writers, 2);
  EXPECT_EQ(s.handovers, 0u);
  ASSERT_EQ(s.others.size(), 1u);
  EXPECT_EQ(s.others[0], to_string(id(1, 3)));
}

TEST(WriterFollower, CountsEveryChangeOfWriterAsAHandOver) {
  WriterFollower f("teleop/arm/command", false);
  EXPECT_FALSE(f.exclusive());
  f.matched(id(1, 3), true);
  f.matched(id(2, 3), true);
  // What a SHARED reader between two live writers delivers: interleaved samples.
  for (int i = 0; i < 50; ++i) {
    EXPECT_TRUE(f.delivered(id(i % 2 == 0 ? 1 : 2, 3), i % 2 == 0 ? "a" : "b", i));
  }
  FollowedWriter s = f.snapshot();
  EXPECT_EQ(s.handovers, 49u);
  EXPECT_EQ(s.source, "b");

  f.matched(id(1, 3), false);  // "a" left
  f.matched(id(9, 3), false);  // never matched: ignored
  s = f.snapshot();
  EXPECT_EQ(s.writers, 1);
  EXPECT_TRUE(s.others.empty());
  EXPECT_EQ(s.writer, to_string(id(2, 3)));
}

TEST(WriterFollower, TheFollowedWriterLeavingKeepsItsNameUntilAnotherIsDelivered) {
  WriterFollower f("teleop/hand/command", true);
  f.matched(id(1, 3), true);
  EXPECT_TRUE(f.delivered(id(1, 3), "a", 0));
  f.matched(id(1, 3), false);
  FollowedWriter s = f.snapshot();
  EXPECT_EQ(s.writers, 0);
  EXPECT_EQ(s.source, "a");  // the last commands applied were a's
  f.matched(id(2, 3), true);
  EXPECT_TRUE(f.delivered(id(2, 3), "b", 1));
  s = f.snapshot();
  EXPECT_EQ(s.source, "b");
  EXPECT_EQ(s.handovers, 1u);
}

constexpr std::int64_t kMs = 1'000'000;

TEST(WriterFollowerArbitration, AnotherWritersSamplesAreHeldBackWhileTheFollowedOneIsAlive) {
  WriterFollower f("teleop/hand/command", false, 50 * kMs);
  f.matched(id(1, 3), true);
  f.matched(id(2, 3), true);
  // Interleaved (a SHARED profile, two live writers): only the first writer is obeyed.
  std::size_t delivered_b = 0;
  for (int i = 0; i < 200; ++i) {
    const bool a = i % 2 == 0;
    const bool out = f.delivered(id(a ? 1 : 2, 3), a ? "a" : "b", i * 5 * kMs);
    if (a) {
      EXPECT_TRUE(out);
    }
    if (!a && out) ++delivered_b;
  }
  EXPECT_EQ(delivered_b, 0u);
  const FollowedWriter s = f.snapshot();
  EXPECT_EQ(s.source, "a");
  EXPECT_EQ(s.handovers, 0u);
  EXPECT_EQ(s.held_back, 100u);
}

TEST(WriterFollowerArbitration, OneSampleOfTheOtherWriterAfterAJointPauseIsNeverApplied) {
  WriterFollower f("teleop/hand/command", true, 50 * kMs);
  EXPECT_TRUE(f.delivered(id(1, 3), "a", 0));
  // Both paused 300 ms; Fast DDS dropped the owner at its deadline, b's sample came first.
  EXPECT_FALSE(f.delivered(id(2, 3), "b", 300 * kMs));
  EXPECT_TRUE(f.delivered(id(1, 3), "a", 301 * kMs));
  EXPECT_FALSE(f.delivered(id(2, 3), "b", 310 * kMs));  // a pending hand-over starts again
  EXPECT_EQ(f.snapshot().handovers, 0u);
}

TEST(WriterFollowerArbitration, TheOtherWriterTakesOverOnceItWasTheOnlyOneForTheConfirmTime) {
  WriterFollower f("teleop/hand/command", true, 50 * kMs);
  EXPECT_TRUE(f.delivered(id(1, 3), "a", 0));
  // a died: b's samples every 10 ms; held back until b has been alone for 50 ms.
  std::int64_t t = 100 * kMs;
  for (; t < 150 * kMs; t += 10 * kMs) EXPECT_FALSE(f.delivered(id(2, 3), "b", t)) << t;
  EXPECT_TRUE(f.delivered(id(2, 3), "b", t));
  EXPECT_TRUE(f.delivered(id(2, 3), "b", t + 10 * kMs));
  const FollowedWriter s = f.snapshot();
  EXPECT_EQ(s.source, "b");
  EXPECT_EQ(s.handovers, 1u);
  EXPECT_EQ(s.held_back, 5u);
  // And a's late sample (a came back) is now the one held back.
  EXPECT_FALSE(f.delivered(id(1, 3), "a", t + 20 * kMs));
}

TEST(WriterFollowerArbitration, AWriterThatLeftIsNotWaitedFor) {
  WriterFollower f("teleop/arm/command", true, 50 * kMs);
  f.matched(id(1, 3), true);
  EXPECT_TRUE(f.delivered(id(1, 3), "a", 0));
  f.matched(id(1, 3), false);  // a exited cleanly
  f.matched(id(2, 3), true);
  EXPECT_TRUE(f.delivered(id(2, 3), "b", 10 * kMs));
  EXPECT_EQ(f.snapshot().source, "b");
}

TEST(WriterFollowerArbitration, WithoutConfirmTimeEverySampleIsDelivered) {
  WriterFollower f("teleop/glove", false);
  EXPECT_TRUE(f.delivered(id(1, 3), "a", 0));
  EXPECT_TRUE(f.delivered(id(2, 3), "b", 1));
  EXPECT_EQ(f.snapshot().handovers, 1u);
}

}  // namespace
}  // namespace teleop::dds
