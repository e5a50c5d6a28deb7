#include "teleop/can/codec.hpp"

#include <algorithm>
#include <cmath>

namespace teleop::can {

EncodeStatus encode_joints(std::uint32_t base_id, std::uint8_t seq, std::span<const double> joints,
                           std::vector<Frame>& frames, double unit) {
  frames.clear();  // a refused vector leaves nothing to send
  if (joints.size() > kMaxJoints) return EncodeStatus::kTooManyJoints;
  if (!(unit > 0.0) || !std::isfinite(unit)) return EncodeStatus::kOutOfRange;
  std::uint8_t stream[2 * kMaxJoints] = {};
  for (std::size_t i = 0; i < joints.size(); ++i) {
    if (!std::isfinite(joints[i]) || std::abs(joints[i]) > kMaxCount * unit) {
      return EncodeStatus::kOutOfRange;
    }
    // |joints[i] / unit| <= kMaxCount (+ a rounding ulp): lround stays within int16.
    const long rounded = std::clamp<long>(std::lround(joints[i] / unit), -kMaxCount, kMaxCount);
    const auto counts = static_cast<std::int16_t>(rounded);
    const auto bits = static_cast<std::uint16_t>(counts);
    stream[2 * i] = static_cast<std::uint8_t>(bits & 0xFF);
    stream[2 * i + 1] = static_cast<std::uint8_t>(bits >> 8);
  }
  const std::size_t bytes = 2 * joints.size();
  frames.clear();
  for (std::size_t k = 0; k < segment_count(joints.size()); ++k) {
    Frame f;
    f.id = base_id + static_cast<std::uint32_t>(k);
    const std::size_t begin = 7 * k;
    const std::size_t len = std::min<std::size_t>(7, bytes - begin);
    f.dlc = static_cast<std::uint8_t>(1 + len);
    f.data[0] = seq;
    std::copy_n(stream + begin, len, f.data.begin() + 1);
    frames.push_back(f);
  }
  return EncodeStatus::kOk;
}

Frame encode_heartbeat(std::uint32_t id, const Heartbeat& hb) {
  Frame f;
  f.id = id;
  f.data[0] = hb.counter;
  f.data[1] = hb.state;
  if (id == kHandHeartbeatId) {
    f.dlc = hb.profile_id == kNoProfile ? 3 : 5;
    f.data[2] = hb.error;
    if (hb.profile_id != kNoProfile) {
      f.data[3] = hb.profile_id;
      f.data[4] = hb.joint_count;
    }
  } else {
    f.dlc = 6;
    for (std::size_t i = 0; i < 4; ++i) {
      f.data[2 + i] = static_cast<std::uint8_t>(hb.session >> (8 * i));
    }
  }
  return f;
}

std::optional<Heartbeat> decode_heartbeat(std::uint32_t id, const Frame& frame) {
  if (frame.is_error() || frame.id != id) return std::nullopt;
  if (id == kHostHeartbeatId) {
    if ((frame.dlc != 2 && frame.dlc != 6) ||
        frame.data[1] > static_cast<std::uint8_t>(HostState::kSafePose)) {
      return std::nullopt;
    }
    if (frame.dlc == 2) return Heartbeat{frame.data[0], frame.data[1], 0, kNoSession};
    std::uint32_t session = 0;
    for (std::size_t i = 0; i < 4; ++i) {
      session |= static_cast<std::uint32_t>(frame.data[2 + i]) << (8 * i);
    }
    if (session == kNoSession) return std::nullopt;
    return Heartbeat{frame.data[0], frame.data[1], 0, session};
  }
  if (id == kHandHeartbeatId) {
    if ((frame.dlc != 3 && frame.dlc != 5) ||
        frame.data[1] > static_cast<std::uint8_t>(HandCondition::kFault) ||
        frame.data[2] > static_cast<std::uint8_t>(HandError::kFrozen)) {
      return std::nullopt;
    }
    if (frame.dlc == 3) return Heartbeat{frame.data[0], frame.data[1], frame.data[2], kNoSession};
    if (frame.data[3] == kNoProfile || frame.data[4] == 0 || frame.data[4] > kMaxJoints) {
      return std::nullopt;
    }
    return Heartbeat{frame.data[0], frame.data[1], frame.data[2],
                     kNoSession,    frame.data[3], frame.data[4]};
  }
  return std::nullopt;
}

SegmentAssembler::SegmentAssembler(std::uint32_t base_id, std::size_t joint_count, double unit)
    : base_id_(base_id),
      joint_count_(joint_count),
      unit_(unit),
      segments_(segment_count(joint_count)),
      stream_(2 * joint_count),
      joints_(joint_count) {}

FeedStatus SegmentAssembler::feed(const Frame& frame) {
  if (frame.is_error()) return FeedStatus::kIgnored;
  if (frame.id < base_id_ || frame.id >= base_id_ + segments_) return FeedStatus::kIgnored;
  const std::size_t k = frame.id - base_id_;
  const std::size_t begin = 7 * k;
  const std::size_t len = std::min<std::size_t>(7, stream_.size() - begin);
  if (frame.dlc != 1 + len) {
    next_ = 0;
    return FeedStatus::kBadLength;
  }
  if (k == 0) {
    seq_ = frame.data[0];
  } else if (k != next_ || frame.data[0] != seq_) {
    next_ = 0;
    return FeedStatus::kOutOfOrder;
  }
  std::copy_n(frame.data.begin() + 1, len, stream_.begin() + static_cast<std::ptrdiff_t>(begin));
  next_ = k + 1;
  if (next_ < segments_) return FeedStatus::kIncomplete;
  next_ = 0;
  for (std::size_t i = 0; i < joint_count_; ++i) {
    const auto bits = static_cast<std::uint16_t>(stream_[2 * i] | stream_[2 * i + 1] << 8);
    joints_[i] = static_cast<std::int16_t>(bits) * unit_;
  }
  return FeedStatus::kComplete;
}

}  // namespace teleop::can
