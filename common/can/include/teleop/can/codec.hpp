#pragma once
// The hand protocol's codec, version 2 (docs/can-protocol.md): joint vectors and heartbeats.
// Pure code.
//
// A vector of N joints travels as int16 little-endian counts of a unit the hand profile fixes
// (its can_scale: 0.1 mrad for the SAH's joints in rad, 1e-4 for the ADAPT's motor commands
// 0..1), packed as a byte stream of 2N bytes over ceil(2N / 7) segment frames with ids
// base+0, base+1, ...; byte 0 of every segment is the vector's 8-bit sequence counter, bytes
// 1..7 carry the stream. The last segment is the commit: the receiver applies the vector only
// when every segment of one sequence number arrived in order. 13 SAH joints -> 4 frames,
// 12 ADAPT motors -> 4 frames.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "teleop/can/frame.hpp"

namespace teleop::can {

constexpr std::uint32_t kCommandBaseId = 0x100;    // host -> hand: joint setpoints
constexpr std::uint32_t kStateBaseId = 0x180;      // hand -> host: measured joints
constexpr std::uint32_t kHostHeartbeatId = 0x700;  // host -> hand
constexpr std::uint32_t kHandHeartbeatId = 0x701;  // hand -> host
constexpr std::int32_t kMaxCount = 32767;          // the int16 range, symmetric
constexpr double kJointUnitRad = 1e-4;             // the default unit: one count = 0.1 mrad
constexpr double kJointLimitRad = kMaxCount * kJointUnitRad;
constexpr std::size_t kMaxJoints = 16;

/// Number of segment frames a vector of `joint_count` joints needs.
constexpr std::size_t segment_count(std::size_t joint_count) { return (2 * joint_count + 6) / 7; }
constexpr std::uint32_t kMaxSegments = segment_count(kMaxJoints);

/// True when 8-bit sequence number `seq` is newer than `last` (serial-number arithmetic:
/// up to 127 ahead; an equal or older number is stale).
constexpr bool seq_newer(std::uint8_t seq, std::uint8_t last) {
  const auto ahead = static_cast<std::uint8_t>(seq - last);
  return ahead >= 1 && ahead <= 127;
}

/// What the host says of itself in its heartbeat.
enum class HostState : std::uint8_t { kIdle = 0, kCommanding = 1, kHolding = 2, kSafePose = 3 };
/// What the hand says of itself in its heartbeat.
enum class HandCondition : std::uint8_t { kOk = 0, kFault = 1 };
/// Why the hand refused something or stopped following; the last one stays until the next
/// applied command.
enum class HandError : std::uint8_t {
  kNone = 0,
  kSetpointOutOfRange = 1,  // a setpoint beyond the joint range: command not applied
  kStaleSequence = 2,       // a command whose sequence number is not newer: not applied
  kHostHeartbeatLost = 3,   // no host heartbeat: holding the current position
  kFrozen = 4,              // the joints do not follow the setpoints
};

constexpr std::uint8_t kProtocolVersion = 2;

/// A host session number of 0: not known (a version-1 host heartbeat carries none).
constexpr std::uint32_t kNoSession = 0;

/// A hand profile id of 0: not announced (a hand heartbeat of DLC 3, from a hand that
/// predates profiles: an SAH hand).
constexpr std::uint8_t kNoProfile = 0;

struct Heartbeat {
  std::uint8_t counter = 0;  // +1 per heartbeat
  std::uint8_t state = 0;    // HostState (host) or HandCondition (hand)
  std::uint8_t error = 0;    // HandError (hand); 0 from the host
  /// Host only: the host session, a nonzero number the host picks at start (different from
  /// its previous run's). A hand resets its sequence expectation when it changes.
  /// kNoSession from a version-1 host, and in hand heartbeats.
  std::uint32_t session = kNoSession;
  /// Hand only: the id of the hand profile it runs (docs/hands.md; 1 SAH, 2 ADAPT) and its
  /// joint count, 1..kMaxJoints. kNoProfile (and joint_count 0) from a hand that does not
  /// announce one, and in host heartbeats.
  std::uint8_t profile_id = kNoProfile;
  std::uint8_t joint_count = 0;
};

/// Host heartbeat: id 0x700, DLC 6 (counter, HostState, session as u32 little-endian).
/// Hand heartbeat: id 0x701, DLC 5 (counter, HandCondition, HandError, profile id, joint
/// count) when profile_id is set, else DLC 3 (the first three only).
Frame encode_heartbeat(std::uint32_t id, const Heartbeat& hb);
/// nullopt when the frame is not a heartbeat of that id with the right DLC, or a field is out
/// of range. A version-1 host heartbeat (DLC 2: counter, HostState) decodes with session
/// kNoSession; a version-2 one with session 0 is malformed. A hand heartbeat of DLC 3 decodes
/// with kNoProfile; one of DLC 5 with profile id 0 or a joint count outside 1..kMaxJoints is
/// malformed.
[[nodiscard]] std::optional<Heartbeat> decode_heartbeat(std::uint32_t id, const Frame& frame);

enum class EncodeStatus { kOk, kOutOfRange, kTooManyJoints };

/// Encodes `joints` into segment frames starting at `base_id`, as counts of `unit` (rad per
/// count by default; a hand profile's can_scale, > 0). Values must be finite and within
/// +-kMaxCount * unit; the caller saturates to the joint limits first. Allocation-free once
/// `frames` has the capacity of a vector's segments.
[[nodiscard]] EncodeStatus encode_joints(std::uint32_t base_id, std::uint8_t seq,
                                         std::span<const double> joints, std::vector<Frame>& frames,
                                         double unit = kJointUnitRad);

enum class FeedStatus {
  kIncomplete,  // segment accepted, more to come
  kComplete,    // commit received: vector() and seq() hold a whole vector
  kIgnored,     // not a segment of this assembler's id range
  kBadLength,   // wrong DLC for this segment
  kOutOfOrder,  // a segment arrived without its predecessors, or with another seq
};

/// Reassembles one joint vector from its segments. Not thread-safe; feed() allocates nothing.
class SegmentAssembler {
 public:
  /// `unit`: what one count is (rad by default; a hand profile's can_scale, > 0).
  SegmentAssembler(std::uint32_t base_id, std::size_t joint_count, double unit = kJointUnitRad);
  [[nodiscard]] FeedStatus feed(const Frame& frame);
  std::uint8_t seq() const { return seq_; }
  /// The last complete vector, counts times the unit; valid after feed() returned kComplete.
  const std::vector<double>& vector() const { return joints_; }

 private:
  std::uint32_t base_id_;
  std::size_t joint_count_;
  double unit_;
  std::size_t segments_;
  std::size_t next_ = 0;  // index of the segment expected next
  std::uint8_t seq_ = 0;
  std::vector<std::uint8_t> stream_;
  std::vector<double> joints_;
};

}  // namespace teleop::can
