// Fuzzes the hand protocol's codec (teleop::can): decode_heartbeat and SegmentAssembler::feed
// on arbitrary frame sequences, as the hand server and the simulated hand receive them.
//
// Input: byte 0 picks the assembler's joint count (1..16), byte 1 its id range (bit 0:
// commands or states) and its unit (bit 1: 0.1 mrad, the SAH's and the ADAPT's 1e-4 per
// count, or 1e-3 per count, a coarser profile's); then one frame per 11 bytes: id (2 bytes,
// little-endian, 11 bits), dlc (0..15: a DLC above 8 is what a broken transport could hand
// over), 8 data bytes. The top bit of the
// id bytes marks an error frame.
//
// Invariants: a decoded heartbeat has its fields in range and encodes back to the frame (a
// version-1 host heartbeat, DLC 2, back to its counter and state in a version-2 frame; a hand
// heartbeat of DLC 3 without a profile, one of DLC 5 with its profile id and joint count); a
// complete vector has the configured length, finite values within the int16 range of the unit
// and, encoded again with its sequence number and unit, gives exactly the segments that were
// fed; encode_joints of a vector the assembler produced is accepted and round-trips.

#include <cmath>
#include <deque>
#include <vector>

#include "fuzz_support.hpp"
#include "teleop/can/codec.hpp"

namespace {

namespace tc = teleop::can;

void check_heartbeat(std::uint32_t id, const tc::Frame& f) {
  const auto hb = tc::decode_heartbeat(id, f);
  if (!hb) return;
  FUZZ_CHECK(!f.is_error() && f.id == id);
  if (id == tc::kHostHeartbeatId) {
    FUZZ_CHECK(hb->state <= static_cast<std::uint8_t>(tc::HostState::kSafePose));
    FUZZ_CHECK(hb->error == 0);
  } else {
    FUZZ_CHECK(hb->state <= static_cast<std::uint8_t>(tc::HandCondition::kFault));
    FUZZ_CHECK(hb->error <= static_cast<std::uint8_t>(tc::HandError::kFrozen));
    FUZZ_CHECK(hb->session == tc::kNoSession);
    // DLC 3: a hand that announces no profile; DLC 5: its profile id and joint count.
    FUZZ_CHECK(f.dlc == 3 || f.dlc == 5);
    if (f.dlc == 3) {
      FUZZ_CHECK(hb->profile_id == tc::kNoProfile && hb->joint_count == 0);
    } else {
      FUZZ_CHECK(hb->profile_id != tc::kNoProfile);
      FUZZ_CHECK(hb->joint_count >= 1 && hb->joint_count <= tc::kMaxJoints);
    }
  }
  const tc::Frame back = tc::encode_heartbeat(id, *hb);
  FUZZ_CHECK(back.id == f.id);
  if (id == tc::kHostHeartbeatId && f.dlc == 2) {
    // A version-1 host heartbeat (no session): this host encodes only version 2, so the
    // round trip keeps counter and state and the decoded session is "not known".
    FUZZ_CHECK(hb->session == tc::kNoSession);
    FUZZ_CHECK(back.dlc == 6 && back.data[0] == f.data[0] && back.data[1] == f.data[1]);
    return;
  }
  if (id == tc::kHostHeartbeatId) FUZZ_CHECK(hb->session != tc::kNoSession);
  FUZZ_CHECK(back.dlc == f.dlc);
  for (std::size_t i = 0; i < f.dlc && i < 8; ++i) FUZZ_CHECK(back.data[i] == f.data[i]);
}

bool same_segment(const tc::Frame& a, const tc::Frame& b) {
  if (a.id != b.id || a.dlc != b.dlc || a.dlc > 8) return false;
  for (std::size_t i = 0; i < a.dlc; ++i) {
    if (a.data[i] != b.data[i]) return false;
  }
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 2) return 0;
  const std::size_t joints = 1 + data[0] % tc::kMaxJoints;
  const std::uint32_t base = data[1] & 1 ? tc::kStateBaseId : tc::kCommandBaseId;
  const double unit = data[1] & 2 ? 1e-3 : tc::kJointUnitRad;
  const std::size_t segments = tc::segment_count(joints);
  tc::SegmentAssembler assembler(base, joints, unit);
  std::deque<tc::Frame> accepted;  // the last segments fed that were accepted, in order

  for (std::size_t at = 2; at + 11 <= size; at += 11) {
    const std::uint8_t* p = data + at;
    tc::Frame f;
    const auto raw_id = static_cast<std::uint32_t>(p[0] | p[1] << 8);
    f.id = raw_id & 0x7FF;
    f.error_class = raw_id & 0x8000 ? (raw_id & 0x7FF) | 1u : 0u;
    f.dlc = static_cast<std::uint8_t>(p[2] & 0x0F);
    for (std::size_t i = 0; i < 8; ++i) f.data[i] = p[3 + i];

    check_heartbeat(tc::kHostHeartbeatId, f);
    check_heartbeat(tc::kHandHeartbeatId, f);

    const tc::FeedStatus st = assembler.feed(f);
    if (st == tc::FeedStatus::kIgnored) {
      FUZZ_CHECK(f.is_error() || f.id < base || f.id >= base + segments);
      continue;
    }
    FUZZ_CHECK(!f.is_error() && f.id >= base && f.id < base + segments);
    if (st == tc::FeedStatus::kBadLength || st == tc::FeedStatus::kOutOfOrder) {
      accepted.clear();
      continue;
    }
    if (f.id == base) accepted.clear();
    accepted.push_back(f);
    if (st == tc::FeedStatus::kIncomplete) continue;

    FUZZ_CHECK(st == tc::FeedStatus::kComplete);
    FUZZ_CHECK(f.id == base + segments - 1);  // only the last segment commits
    FUZZ_CHECK(accepted.size() == segments);
    const std::vector<double>& v = assembler.vector();
    FUZZ_CHECK(v.size() == joints);
    bool encodable = true;
    for (const double q : v) {
      FUZZ_CHECK(std::isfinite(q));
      FUZZ_CHECK(q >= -32768 * unit && q <= tc::kMaxCount * unit);
      encodable = encodable && std::abs(q) <= tc::kMaxCount * unit;
    }
    FUZZ_CHECK(assembler.seq() == f.data[0]);
    std::vector<tc::Frame> again;
    const tc::EncodeStatus es = tc::encode_joints(base, assembler.seq(), v, again, unit);
    if (encodable) {
      FUZZ_CHECK(es == tc::EncodeStatus::kOk);
      FUZZ_CHECK(again.size() == segments);
      for (std::size_t k = 0; k < segments; ++k) FUZZ_CHECK(same_segment(again[k], accepted[k]));
    } else {
      // -32768 counts: on the wire, but below -kMaxCount units, so never encoded.
      FUZZ_CHECK(es == tc::EncodeStatus::kOutOfRange && again.empty());
    }
    accepted.clear();
  }
  return 0;
}
