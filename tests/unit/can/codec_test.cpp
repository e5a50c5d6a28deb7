// The hand protocol's joint-vector codec: encode_joints and SegmentAssembler.

#include "teleop/can/codec.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

namespace teleop::can {
namespace {

constexpr double kRoundTripTolerance = 0.5e-4 + 1e-12;  // half a count, plus rounding

std::vector<double> sah_like_joints() {
  return {0.0,  -0.26, 1.57, 0.7854, 0.1234,  -0.0001, 1.0,
          0.26, 0.333, 3.2,  -3.2,   0.00005, -1.23456};
}

std::vector<Frame> encode(std::uint32_t base, std::uint8_t seq, const std::vector<double>& j) {
  std::vector<Frame> frames;
  EXPECT_EQ(encode_joints(base, seq, j, frames), EncodeStatus::kOk);
  return frames;
}

/// Feeds every frame; returns the status of the last one.
FeedStatus feed_all(SegmentAssembler& assembler, const std::vector<Frame>& frames) {
  FeedStatus last = FeedStatus::kIgnored;
  for (const Frame& f : frames) last = assembler.feed(f);
  return last;
}

TEST(SegmentCount, NeedsFourFramesForThirteenSahJoints) { EXPECT_EQ(segment_count(13), 4u); }

TEST(SegmentCount, NeedsFourFramesForTwelveAdaptMotors) { EXPECT_EQ(segment_count(12), 4u); }

TEST(SegmentCount, CarriesSevenBytesPerFrame) {
  EXPECT_EQ(segment_count(0), 0u);
  EXPECT_EQ(segment_count(1), 1u);   // 2 bytes
  EXPECT_EQ(segment_count(3), 1u);   // 6 bytes
  EXPECT_EQ(segment_count(4), 2u);   // 8 bytes
  EXPECT_EQ(segment_count(7), 2u);   // 14 bytes
  EXPECT_EQ(segment_count(8), 3u);   // 16 bytes
  EXPECT_EQ(segment_count(16), 5u);  // 32 bytes
}

TEST(EncodeJoints, LaysThirteenJointsOutInFourSegmentsWithTheSeqInByteZero) {
  const std::vector<Frame> frames = encode(kCommandBaseId, 0xA5, sah_like_joints());
  ASSERT_EQ(frames.size(), 4u);
  const std::uint8_t dlcs[] = {8, 8, 8, 6};  // 26 bytes: 7 + 7 + 7 + 5
  for (std::size_t k = 0; k < frames.size(); ++k) {
    EXPECT_EQ(frames[k].id, kCommandBaseId + k);
    EXPECT_EQ(frames[k].dlc, dlcs[k]);
    EXPECT_EQ(frames[k].data[0], 0xA5);
  }
}

TEST(EncodeJoints, WritesInt16LittleEndianInTenthsOfAMilliradian) {
  const std::vector<Frame> frames = encode(kCommandBaseId, 0, {0.1234, -0.0002, 3.2767});
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].dlc, 7);
  EXPECT_EQ(frames[0].data[1], 0xD2);  // 1234 = 0x04D2
  EXPECT_EQ(frames[0].data[2], 0x04);
  EXPECT_EQ(frames[0].data[3], 0xFE);  // -2 = 0xFFFE
  EXPECT_EQ(frames[0].data[4], 0xFF);
  EXPECT_EQ(frames[0].data[5], 0xFF);  // 32767 = 0x7FFF
  EXPECT_EQ(frames[0].data[6], 0x7F);
}

TEST(EncodeJoints, RejectsNaN) {
  std::vector<Frame> frames;
  std::vector<double> joints(13, 0.0);
  joints[5] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(encode_joints(kCommandBaseId, 0, joints, frames), EncodeStatus::kOutOfRange);
}

TEST(EncodeJoints, RejectsInfinity) {
  std::vector<Frame> frames;
  std::vector<double> joints(13, 0.0);
  joints[0] = -std::numeric_limits<double>::infinity();
  EXPECT_EQ(encode_joints(kCommandBaseId, 0, joints, frames), EncodeStatus::kOutOfRange);
}

TEST(EncodeJoints, RejectsValuesBeyondTheInt16Range) {
  std::vector<Frame> frames;
  std::vector<double> joints(12, 0.0);
  joints[11] = 3.2768;
  EXPECT_EQ(encode_joints(kStateBaseId, 0, joints, frames), EncodeStatus::kOutOfRange);
  joints[11] = -3.3;
  EXPECT_EQ(encode_joints(kStateBaseId, 0, joints, frames), EncodeStatus::kOutOfRange);
}

TEST(EncodeJoints, AcceptsTheLimitItself) {
  const std::vector<double> joints{kJointLimitRad, -kJointLimitRad};
  SegmentAssembler assembler(kCommandBaseId, joints.size());
  ASSERT_EQ(feed_all(assembler, encode(kCommandBaseId, 1, joints)), FeedStatus::kComplete);
  EXPECT_NEAR(assembler.vector()[0], 3.2767, 1e-12);
  EXPECT_NEAR(assembler.vector()[1], -3.2767, 1e-12);
}

TEST(EncodeJoints, RejectsMoreThanSixteenJoints) {
  std::vector<Frame> frames;
  const std::vector<double> joints(kMaxJoints + 1, 0.0);
  EXPECT_EQ(encode_joints(kCommandBaseId, 0, joints, frames), EncodeStatus::kTooManyJoints);
}

TEST(SegmentAssembler, RoundTripsThirteenJointsWithinHalfACount) {
  const std::vector<double> joints = sah_like_joints();
  SegmentAssembler assembler(kCommandBaseId, joints.size());
  const std::vector<Frame> frames = encode(kCommandBaseId, 7, joints);
  ASSERT_EQ(frames.size(), 4u);
  EXPECT_EQ(assembler.feed(frames[0]), FeedStatus::kIncomplete);
  EXPECT_EQ(assembler.feed(frames[1]), FeedStatus::kIncomplete);
  EXPECT_EQ(assembler.feed(frames[2]), FeedStatus::kIncomplete);
  ASSERT_EQ(assembler.feed(frames[3]), FeedStatus::kComplete);
  EXPECT_EQ(assembler.seq(), 7);
  ASSERT_EQ(assembler.vector().size(), joints.size());
  for (std::size_t i = 0; i < joints.size(); ++i) {
    EXPECT_NEAR(assembler.vector()[i], joints[i], kRoundTripTolerance) << "joint " << i;
  }
}

TEST(SegmentAssembler, RoundTripsTwelveJointsWithinHalfACount) {
  std::vector<double> joints = sah_like_joints();
  joints.pop_back();
  const std::vector<Frame> frames = encode(kStateBaseId, 200, joints);
  ASSERT_EQ(frames.size(), 4u);
  EXPECT_EQ(frames.back().dlc, 4);  // 24 bytes: 7 + 7 + 7 + 3
  SegmentAssembler assembler(kStateBaseId, joints.size());
  ASSERT_EQ(feed_all(assembler, frames), FeedStatus::kComplete);
  EXPECT_EQ(assembler.seq(), 200);
  ASSERT_EQ(assembler.vector().size(), joints.size());
  for (std::size_t i = 0; i < joints.size(); ++i) {
    EXPECT_NEAR(assembler.vector()[i], joints[i], kRoundTripTolerance) << "joint " << i;
  }
}

TEST(SegmentAssembler, RejectsAWrongDlc) {
  std::vector<Frame> frames = encode(kCommandBaseId, 3, sah_like_joints());
  SegmentAssembler assembler(kCommandBaseId, 13);
  frames[0].dlc = 7;
  EXPECT_EQ(assembler.feed(frames[0]), FeedStatus::kBadLength);
  frames[0].dlc = 8;
  frames[3].dlc = 8;  // the last segment carries 5 bytes, so 6 is right
  EXPECT_EQ(assembler.feed(frames[0]), FeedStatus::kIncomplete);
  EXPECT_EQ(assembler.feed(frames[1]), FeedStatus::kIncomplete);
  EXPECT_EQ(assembler.feed(frames[2]), FeedStatus::kIncomplete);
  EXPECT_EQ(assembler.feed(frames[3]), FeedStatus::kBadLength);
}

TEST(SegmentAssembler, DropsTheVectorInProgressAfterAWrongDlc) {
  std::vector<Frame> frames = encode(kCommandBaseId, 3, sah_like_joints());
  SegmentAssembler assembler(kCommandBaseId, 13);
  EXPECT_EQ(assembler.feed(frames[0]), FeedStatus::kIncomplete);
  Frame bad = frames[1];
  bad.dlc = 2;
  EXPECT_EQ(assembler.feed(bad), FeedStatus::kBadLength);
  EXPECT_EQ(assembler.feed(frames[1]), FeedStatus::kOutOfOrder);
}

TEST(SegmentAssembler, RejectsASegmentWithAnotherSeq) {
  const std::vector<Frame> a = encode(kCommandBaseId, 1, sah_like_joints());
  const std::vector<Frame> b = encode(kCommandBaseId, 2, sah_like_joints());
  SegmentAssembler assembler(kCommandBaseId, 13);
  EXPECT_EQ(assembler.feed(a[0]), FeedStatus::kIncomplete);
  EXPECT_EQ(assembler.feed(a[1]), FeedStatus::kIncomplete);
  EXPECT_EQ(assembler.feed(b[2]), FeedStatus::kOutOfOrder);
  EXPECT_EQ(assembler.feed(a[3]), FeedStatus::kOutOfOrder);  // the vector was abandoned
}

TEST(SegmentAssembler, RejectsAVectorWhoseFirstSegmentIsMissing) {
  const std::vector<Frame> frames = encode(kCommandBaseId, 9, sah_like_joints());
  SegmentAssembler assembler(kCommandBaseId, 13);
  EXPECT_EQ(assembler.feed(frames[1]), FeedStatus::kOutOfOrder);
  EXPECT_EQ(assembler.feed(frames[2]), FeedStatus::kOutOfOrder);
  EXPECT_EQ(assembler.feed(frames[3]), FeedStatus::kOutOfOrder);
}

TEST(SegmentAssembler, RejectsASkippedSegment) {
  const std::vector<Frame> frames = encode(kCommandBaseId, 9, sah_like_joints());
  SegmentAssembler assembler(kCommandBaseId, 13);
  EXPECT_EQ(assembler.feed(frames[0]), FeedStatus::kIncomplete);
  EXPECT_EQ(assembler.feed(frames[2]), FeedStatus::kOutOfOrder);
  EXPECT_EQ(assembler.feed(frames[3]), FeedStatus::kOutOfOrder);
}

TEST(SegmentAssembler, IgnoresFramesOutsideItsIdRange) {
  SegmentAssembler assembler(kCommandBaseId, 13);
  Frame f;
  f.dlc = 8;
  for (std::uint32_t id :
       {kCommandBaseId - 1, kCommandBaseId + 4, kStateBaseId, kHostHeartbeatId, kHandHeartbeatId}) {
    f.id = id;
    EXPECT_EQ(assembler.feed(f), FeedStatus::kIgnored) << "id " << id;
  }
}

TEST(SegmentAssembler, CompletesAVectorInterleavedWithOtherIds) {
  const std::vector<double> joints = sah_like_joints();
  const std::vector<Frame> frames = encode(kCommandBaseId, 4, joints);
  Frame heartbeat;
  heartbeat.id = kHostHeartbeatId;
  heartbeat.dlc = 1;
  SegmentAssembler assembler(kCommandBaseId, 13);
  FeedStatus last = FeedStatus::kIgnored;
  for (const Frame& f : frames) {
    EXPECT_EQ(assembler.feed(heartbeat), FeedStatus::kIgnored);
    last = assembler.feed(f);
  }
  ASSERT_EQ(last, FeedStatus::kComplete);
  EXPECT_NEAR(assembler.vector()[12], joints[12], kRoundTripTolerance);
}

TEST(SegmentAssembler, RestartsOnANewFirstSegment) {
  std::vector<double> second = sah_like_joints();
  second[0] = 0.5;
  const std::vector<Frame> a = encode(kCommandBaseId, 1, sah_like_joints());
  const std::vector<Frame> b = encode(kCommandBaseId, 2, second);
  SegmentAssembler assembler(kCommandBaseId, 13);
  EXPECT_EQ(assembler.feed(a[0]), FeedStatus::kIncomplete);
  EXPECT_EQ(assembler.feed(a[1]), FeedStatus::kIncomplete);
  ASSERT_EQ(feed_all(assembler, b), FeedStatus::kComplete);
  EXPECT_EQ(assembler.seq(), 2);
  EXPECT_NEAR(assembler.vector()[0], 0.5, kRoundTripTolerance);
}

TEST(SegmentAssembler, KeepsTheLastCompleteVectorWhileAnotherFails) {
  std::vector<double> second = sah_like_joints();
  for (double& v : second) v = -v;
  const std::vector<Frame> a = encode(kCommandBaseId, 1, sah_like_joints());
  const std::vector<Frame> b = encode(kCommandBaseId, 2, second);
  SegmentAssembler assembler(kCommandBaseId, 13);
  ASSERT_EQ(feed_all(assembler, a), FeedStatus::kComplete);
  EXPECT_EQ(assembler.feed(b[0]), FeedStatus::kIncomplete);
  EXPECT_EQ(assembler.feed(b[1]), FeedStatus::kIncomplete);
  EXPECT_EQ(assembler.feed(b[3]), FeedStatus::kOutOfOrder);
  const std::vector<double> expected = sah_like_joints();
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_NEAR(assembler.vector()[i], expected[i], kRoundTripTolerance) << "joint " << i;
  }
}

TEST(SegmentAssembler, RoundTripsRandomVectorsWithinHalfACount) {
  int seed{42};
  std::mt19937 gen(static_cast<std::mt19937::result_type>(seed));
  std::uniform_real_distribution<double> value(-3.2, 3.2);
  std::uniform_int_distribution<std::size_t> count(1, kMaxJoints);
  std::uniform_int_distribution<int> seq_byte(0, 255);
  std::vector<Frame> frames;
  for (int n = 0; n < 2000; ++n) {
    const std::size_t joint_count = n % 2 == 0 ? 13 : count(gen);
    std::vector<double> joints(joint_count);
    for (double& v : joints) v = value(gen);
    const auto seq = static_cast<std::uint8_t>(seq_byte(gen));
    ASSERT_EQ(encode_joints(kCommandBaseId, seq, joints, frames), EncodeStatus::kOk);
    ASSERT_EQ(frames.size(), segment_count(joint_count)) << "vector " << n;
    SegmentAssembler assembler(kCommandBaseId, joint_count);
    ASSERT_EQ(feed_all(assembler, frames), FeedStatus::kComplete) << "vector " << n;
    ASSERT_EQ(assembler.seq(), seq);
    for (std::size_t i = 0; i < joint_count; ++i) {
      ASSERT_NEAR(assembler.vector()[i], joints[i], kRoundTripTolerance)
          << "vector " << n << ", joint " << i;
    }
  }
}

}  // namespace
}  // namespace teleop::can

namespace teleop::can {
namespace {

TEST(SequenceNumbers, NewerIsUpTo127AheadModulo256) {
  EXPECT_TRUE(seq_newer(1, 0));
  EXPECT_TRUE(seq_newer(0, 255));  // wraps
  EXPECT_TRUE(seq_newer(127, 0));
  EXPECT_FALSE(seq_newer(128, 0));  // too far ahead: older, from the other side
  EXPECT_FALSE(seq_newer(5, 5));    // a repeat is stale
  EXPECT_FALSE(seq_newer(4, 5));
}

TEST(Heartbeat, RoundTripsBothDirections) {
  const Frame host = encode_heartbeat(kHostHeartbeatId, {7, 1, 0, 0xA1B2C3D4});
  EXPECT_EQ(host.dlc, 6);
  const auto h = decode_heartbeat(kHostHeartbeatId, host);
  ASSERT_TRUE(h.has_value());
  EXPECT_EQ(h->counter, 7);
  EXPECT_EQ(h->state, 1);
  EXPECT_EQ(h->session, 0xA1B2C3D4u);
  const Frame hand = encode_heartbeat(kHandHeartbeatId, {9, 1, 4});
  EXPECT_EQ(hand.dlc, 3);
  const auto d = decode_heartbeat(kHandHeartbeatId, hand);
  ASSERT_TRUE(d.has_value());
  EXPECT_EQ(d->error, 4);
  EXPECT_EQ(d->session, kNoSession);
}

TEST(Heartbeat, CarriesTheHostSessionLittleEndianInBytesTwoToFive) {
  const Frame host = encode_heartbeat(kHostHeartbeatId, {0, 0, 0, 0x04030201});
  EXPECT_EQ(host.data[2], 0x01);
  EXPECT_EQ(host.data[3], 0x02);
  EXPECT_EQ(host.data[4], 0x03);
  EXPECT_EQ(host.data[5], 0x04);
}

TEST(Heartbeat, ReadsAVersionOneHostHeartbeatAsOneWithoutASession) {
  // What a version-1 host sends: DLC 2, counter and host state; no codec writes it any more.
  Frame v1;
  v1.id = kHostHeartbeatId;
  v1.dlc = 2;
  v1.data[0] = 3;
  v1.data[1] = static_cast<std::uint8_t>(HostState::kCommanding);
  const auto h = decode_heartbeat(kHostHeartbeatId, v1);
  ASSERT_TRUE(h.has_value());
  EXPECT_EQ(h->counter, 3);
  EXPECT_EQ(h->state, 1);
  EXPECT_EQ(h->session, kNoSession);
}

TEST(Heartbeat, RejectsAVersionTwoHostHeartbeatWithoutASession) {
  const Frame f = encode_heartbeat(kHostHeartbeatId, {1, 0, 0, kNoSession});
  EXPECT_EQ(f.dlc, 6);
  EXPECT_FALSE(decode_heartbeat(kHostHeartbeatId, f).has_value());
}

TEST(Heartbeat, RejectsAHostHeartbeatOfAnotherLengthOrAnUnknownState) {
  Frame f = encode_heartbeat(kHostHeartbeatId, {1, 0, 0, 42});
  for (int dlc : {0, 1, 3, 4, 5, 7, 8}) {
    f.dlc = static_cast<std::uint8_t>(dlc);
    EXPECT_FALSE(decode_heartbeat(kHostHeartbeatId, f).has_value()) << "DLC " << dlc;
  }
  f = encode_heartbeat(kHostHeartbeatId, {1, 4, 0, 42});  // host state 4 unknown
  EXPECT_FALSE(decode_heartbeat(kHostHeartbeatId, f).has_value());
}

TEST(Heartbeat, RejectsWrongIdDlcAndFieldsOutOfRange) {
  Frame f = encode_heartbeat(kHandHeartbeatId, {1, 0, 0});
  EXPECT_FALSE(decode_heartbeat(kHostHeartbeatId, f).has_value());  // another id
  f.dlc = 2;
  EXPECT_FALSE(decode_heartbeat(kHandHeartbeatId, f).has_value());  // wrong DLC
  f = encode_heartbeat(kHandHeartbeatId, {1, 2, 0});                // condition 2 unknown
  EXPECT_FALSE(decode_heartbeat(kHandHeartbeatId, f).has_value());
  f = encode_heartbeat(kHandHeartbeatId, {1, 0, 9});  // error 9 unknown
  EXPECT_FALSE(decode_heartbeat(kHandHeartbeatId, f).has_value());
  Frame err;
  err.error_class = CAN_ERR_BUSOFF;
  EXPECT_FALSE(decode_heartbeat(kHandHeartbeatId, err).has_value());  // an error frame
}

TEST(Heartbeat, AnnouncesTheHandProfileInBytesThreeAndFourWithDlcFive) {
  const Frame hand = encode_heartbeat(kHandHeartbeatId, {9, 0, 0, kNoSession, 2, 12});
  EXPECT_EQ(hand.dlc, 5);
  EXPECT_EQ(hand.data[3], 2);
  EXPECT_EQ(hand.data[4], 12);
  const auto d = decode_heartbeat(kHandHeartbeatId, hand);
  ASSERT_TRUE(d.has_value());
  EXPECT_EQ(d->counter, 9);
  EXPECT_EQ(d->profile_id, 2);
  EXPECT_EQ(d->joint_count, 12);
}

TEST(Heartbeat, ReadsAHandHeartbeatOfDlcThreeAsOneWithoutAProfile) {
  const Frame old = encode_heartbeat(kHandHeartbeatId, {4, 0, 2});
  ASSERT_EQ(old.dlc, 3);
  const auto d = decode_heartbeat(kHandHeartbeatId, old);
  ASSERT_TRUE(d.has_value());
  EXPECT_EQ(d->error, 2);
  EXPECT_EQ(d->profile_id, kNoProfile);
  EXPECT_EQ(d->joint_count, 0);
}

TEST(Heartbeat, RejectsAProfileAnnouncementWithoutAnIdOrWithAJointCountOutOfRange) {
  Frame f = encode_heartbeat(kHandHeartbeatId, {1, 0, 0, kNoSession, 1, 13});
  f.data[3] = kNoProfile;
  EXPECT_FALSE(decode_heartbeat(kHandHeartbeatId, f).has_value()) << "profile id 0";
  f = encode_heartbeat(kHandHeartbeatId, {1, 0, 0, kNoSession, 1, 0});
  EXPECT_FALSE(decode_heartbeat(kHandHeartbeatId, f).has_value()) << "0 joints";
  f = encode_heartbeat(kHandHeartbeatId, {1, 0, 0, kNoSession, 1, kMaxJoints + 1});
  EXPECT_FALSE(decode_heartbeat(kHandHeartbeatId, f).has_value()) << "17 joints";
  f = encode_heartbeat(kHandHeartbeatId, {1, 0, 0, kNoSession, 1, 13});
  for (int dlc : {4, 6, 8}) {
    f.dlc = static_cast<std::uint8_t>(dlc);
    EXPECT_FALSE(decode_heartbeat(kHandHeartbeatId, f).has_value()) << "DLC " << dlc;
  }
}

// The ADAPT's motor commands (0..1) in counts of 1e-4: 0..10000, a resolution of 0.01 %.
TEST(EncodeJoints, CarriesMotorUnitsInCountsOfTheProfilesScale) {
  const std::vector<double> motors = {0.0,     0.1,     0.125,   0.5,  0.77, 1.0,
                                      0.33333, 0.00004, 0.99996, 0.25, 0.75, 0.5};
  std::vector<Frame> frames;
  ASSERT_EQ(encode_joints(kCommandBaseId, 3, motors, frames, 1e-4), EncodeStatus::kOk);
  ASSERT_EQ(frames.size(), 4u);
  EXPECT_EQ(frames[3].dlc, 4);  // 24 bytes: 7 + 7 + 7 + 3
  // Motor 5 (1.0) is 10000 counts, little-endian in stream bytes 10, 11.
  EXPECT_EQ(frames[1].data[1 + 3], 10000 & 0xFF);
  EXPECT_EQ(frames[1].data[1 + 4], 10000 >> 8);
  SegmentAssembler assembler(kCommandBaseId, motors.size(), 1e-4);
  ASSERT_EQ(feed_all(assembler, frames), FeedStatus::kComplete);
  for (std::size_t i = 0; i < motors.size(); ++i) {
    EXPECT_NEAR(assembler.vector()[i], motors[i], 0.5e-4 + 1e-12) << "motor " << i;
  }
  // A coarser scale: 1e-3 per count, +-32.767 units.
  ASSERT_EQ(encode_joints(kStateBaseId, 0, std::vector<double>{30.0, -30.0}, frames, 1e-3),
            EncodeStatus::kOk);
  SegmentAssembler coarse(kStateBaseId, 2, 1e-3);
  ASSERT_EQ(feed_all(coarse, frames), FeedStatus::kComplete);
  EXPECT_NEAR(coarse.vector()[0], 30.0, 0.5e-3);
  EXPECT_NEAR(coarse.vector()[1], -30.0, 0.5e-3);
}

TEST(EncodeJoints, RefusesValuesBeyondTheInt16RangeOfTheScaleOrABrokenScale) {
  std::vector<Frame> frames;
  EXPECT_EQ(encode_joints(kCommandBaseId, 0, std::vector<double>{3.3}, frames, 1e-4),
            EncodeStatus::kOutOfRange);
  EXPECT_EQ(encode_joints(kCommandBaseId, 0, std::vector<double>{3.3}, frames, 1e-3),
            EncodeStatus::kOk);
  EXPECT_EQ(encode_joints(kCommandBaseId, 0, std::vector<double>{0.0}, frames, 0.0),
            EncodeStatus::kOutOfRange);
  EXPECT_EQ(encode_joints(kCommandBaseId, 0, std::vector<double>{0.0}, frames, -1e-4),
            EncodeStatus::kOutOfRange);
  EXPECT_EQ(encode_joints(kCommandBaseId, 0, std::vector<double>{0.0}, frames,
                          std::numeric_limits<double>::quiet_NaN()),
            EncodeStatus::kOutOfRange);
  EXPECT_TRUE(frames.empty());
}

TEST(SegmentAssembler, IgnoresErrorFrames) {
  SegmentAssembler a(kStateBaseId, 13);
  Frame err;
  err.error_class = CAN_ERR_BUSOFF;
  err.id = kStateBaseId;  // meaningless for an error frame, and must not be read as data
  EXPECT_EQ(a.feed(err), FeedStatus::kIgnored);
}

}  // namespace
}  // namespace teleop::can
