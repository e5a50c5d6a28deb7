#pragma once
// The hand protocol's joint-vector codec (docs/can-protocol.md). Pure code.
//
// A vector of N joints travels as int16 little-endian in units of 0.1 mrad, packed as a byte
// stream of 2N bytes over ceil(2N / 7) segment frames with ids base+0, base+1, ...; byte 0 of
// every segment is the vector's 8-bit sequence counter, bytes 1..7 carry the stream. The last
// segment is the commit: the receiver applies the vector only when every segment of one
// sequence number arrived in order. 13 SAH joints -> 4 frames, 12 ADAPT motors -> 4 frames.

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "teleop/can/frame.hpp"

namespace teleop::can {

constexpr std::uint32_t kCommandBaseId = 0x100;    // host -> hand: joint setpoints
constexpr std::uint32_t kStateBaseId = 0x180;      // hand -> host: measured joints
constexpr std::uint32_t kHostHeartbeatId = 0x700;  // host -> hand
constexpr std::uint32_t kHandHeartbeatId = 0x701;  // hand -> host
constexpr double kJointUnitRad = 1e-4;             // one count = 0.1 mrad
constexpr double kJointLimitRad = 32767 * kJointUnitRad;
constexpr std::size_t kMaxJoints = 16;

/// Number of segment frames a vector of `joint_count` joints needs.
constexpr std::size_t segment_count(std::size_t joint_count) {
  return (2 * joint_count + 6) / 7;
}

enum class EncodeStatus { kOk, kOutOfRange, kTooManyJoints };

/// Encodes `joints` (rad) into segment frames starting at `base_id`. Values must be finite and
/// within +-kJointLimitRad; the caller saturates to the joint limits first.
[[nodiscard]] EncodeStatus encode_joints(std::uint32_t base_id, std::uint8_t seq,
                                         std::span<const double> joints,
                                         std::vector<Frame>& frames);

enum class FeedStatus {
  kIncomplete,   // segment accepted, more to come
  kComplete,     // commit received: vector() and seq() hold a whole vector
  kIgnored,      // not a segment of this assembler's id range
  kBadLength,    // wrong DLC for this segment
  kOutOfOrder,   // a segment arrived without its predecessors, or with another seq
};

/// Reassembles one joint vector from its segments. Not thread-safe.
class SegmentAssembler {
 public:
  SegmentAssembler(std::uint32_t base_id, std::size_t joint_count);
  [[nodiscard]] FeedStatus feed(const Frame& frame);
  std::uint8_t seq() const { return seq_; }
  /// The last complete vector in rad; valid after feed() returned kComplete.
  const std::vector<double>& vector() const { return joints_; }

 private:
  std::uint32_t base_id_;
  std::size_t joint_count_;
  std::size_t segments_;
  std::size_t next_ = 0;  // index of the segment expected next
  std::uint8_t seq_ = 0;
  std::vector<std::uint8_t> stream_;
  std::vector<double> joints_;
};

}  // namespace teleop::can
