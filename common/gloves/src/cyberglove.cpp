#include "teleop/gloves/cyberglove.hpp"

#include <algorithm>
#include <cmath>

#include "teleop/core/error.hpp"

namespace teleop::gloves {

void FrameSplitter::feed(std::span<const std::uint8_t> bytes,
                         std::vector<std::vector<std::uint8_t>>& out) {
  for (const std::uint8_t b : bytes) {
    if (b == kNul) {
      if (!discarding_) out.push_back(partial_);
      partial_.clear();
      discarding_ = false;
      continue;
    }
    if (discarding_) continue;
    partial_.push_back(b);
    if (partial_.size() > kMaxFrame) {
      ++overlong_;
      partial_.clear();
      discarding_ = true;
    }
  }
}

bool CyberGloveRecord::glove_in() const {
  if (glove_error) return false;
  return !status || (*status & 0x01) != 0;
}

RecordParse parse_record(std::span<const std::uint8_t> frame, int sensors, bool status_byte) {
  RecordParse r;
  if (frame.empty() || (frame[0] != 'G' && frame[0] != 'S')) {
    r.problem = FrameProblem::kHeader;
    return r;
  }
  const std::size_t body = 1 + static_cast<std::size_t>(sensors) + (status_byte ? 1 : 0);
  // The tail holds whole "e" + code pairs only.
  if (frame.size() < body || (frame.size() - body) % 2 != 0) {
    r.problem = FrameProblem::kLength;
    return r;
  }
  CyberGloveRecord rec;
  for (std::size_t i = body; i < frame.size(); i += 2) {
    if (frame[i] != 'e') {
      r.problem = FrameProblem::kTail;
      return r;
    }
    if (frame[i + 1] == 'g') {
      rec.glove_error = true;
    } else if (frame[i + 1] == 's') {
      rec.sample_error = true;
    } else {
      r.problem = FrameProblem::kTail;
      return r;
    }
  }
  rec.sensors.assign(frame.begin() + 1, frame.begin() + 1 + sensors);
  if (status_byte) rec.status = frame[body - 1];
  r.record = std::move(rec);
  return r;
}

std::optional<std::vector<std::uint8_t>> parse_query_reply(std::span<const std::uint8_t> frame,
                                                          char letter, std::size_t value_bytes) {
  if (frame.size() != 2 + value_bytes || frame[0] != '?' ||
      frame[1] != static_cast<std::uint8_t>(letter)) {
    return std::nullopt;
  }
  return std::vector<std::uint8_t>(frame.begin() + 2, frame.end());
}

bool is_set_reply(std::span<const std::uint8_t> frame, char letter) {
  return frame.size() == 1 && frame[0] == static_cast<std::uint8_t>(letter);
}

std::optional<char> error_reply(std::span<const std::uint8_t> frame) {
  // A bare error ("e?"), or one after a command's echo ("?Ge?", "Te n").
  for (std::size_t i = 0; i + 1 < frame.size(); ++i) {
    if (frame[i] == 'e' && (i + 2 == frame.size())) return static_cast<char>(frame[i + 1]);
  }
  return std::nullopt;
}

std::string error_meaning(char code) {
  switch (code) {
    case '?': return "unknown command";
    case 'n': return "bad or too many numbers";
    case 'g': return "glove not plugged into its interface unit";
    case 's': return "sampling too fast";
    case 'y': return "external sync too fast";
    default: return std::string("error code '") + code + "'";
  }
}

std::vector<std::uint8_t> query_command(char letter) {
  return {static_cast<std::uint8_t>('?'), static_cast<std::uint8_t>(letter)};
}

std::vector<std::uint8_t> set_command(char letter, std::uint8_t value) {
  return {static_cast<std::uint8_t>(letter), value};
}

namespace {
/// T's words for a rate: w1 = 115200 / (rate * w2), with w2 the smallest that keeps w1 a
/// 16-bit number (w2 = 1 down to 1.76 Hz).
std::pair<std::uint16_t, std::uint16_t> period_words(double rate_hz) {
  const double r = std::clamp(std::isfinite(rate_hz) ? rate_hz : 100.0, 0.01, 1000.0);
  const double ticks = 115200.0 / r;
  const double w2 = std::max(1.0, std::ceil(ticks / 65535.0));
  const double w1 = std::clamp(std::round(ticks / w2), 1.0, 65535.0);
  return {static_cast<std::uint16_t>(w1), static_cast<std::uint16_t>(w2)};
}
}  // namespace

std::vector<std::uint8_t> stream_period_command(double rate_hz) {
  const auto [w1, w2] = period_words(rate_hz);
  return {static_cast<std::uint8_t>('T'), static_cast<std::uint8_t>(w1 >> 8),
          static_cast<std::uint8_t>(w1 & 0xff), static_cast<std::uint8_t>(w2 >> 8),
          static_cast<std::uint8_t>(w2 & 0xff)};
}

double stream_rate_hz(double rate_hz) {
  const auto [w1, w2] = period_words(rate_hz);
  return 115200.0 / (static_cast<double>(w1) * static_cast<double>(w2));
}

std::size_t record_bytes(int sensors) {
  return 1 + static_cast<std::size_t>(std::max(sensors, 0)) + 1 + 1;
}

double line_record_rate_hz(int baud, int sensors) {
  return static_cast<double>(baud) / (10.0 * static_cast<double>(record_bytes(sensors)));
}

ChannelMap default_channel_map(int sensors) {
  // Project channel c <- glove sensor map[c]. Glove order (22): thumb rotation, thumb MCP,
  // thumb IP, thumb-index abduction, index MCP PIP DIP, middle MCP PIP DIP, middle-index
  // abduction, ring MCP PIP DIP, ring-middle abduction, little MCP PIP DIP, little-ring
  // abduction, palm arch, wrist flexion, wrist abduction. The 18-sensor glove has no DIP.
  if (sensors == 22) {
    return {19, 21, 0, 3, 1, 2, 4, 5, 6, 10, 7, 8, 9, 14, 11, 12, 13, 18, 15, 16, 17, 20};
  }
  if (sensors == 18) {
    return {15, 17, 0, 3, 1, 2, 4, 5, -1, 8, 6, 7, -1, 11, 9, 10, -1, 14, 12, 13, -1, 16};
  }
  throw Error("a CyberGlove with " + std::to_string(sensors) +
              " sensors: this driver knows the 18- and 22-sensor gloves");
}

std::string check_channel_map(const ChannelMap& map, int sensors) {
  std::vector<bool> used(static_cast<std::size_t>(std::max(sensors, 0)), false);
  for (std::size_t c = 0; c < map.size(); ++c) {
    const int s = map[c];
    if (s == -1) continue;
    if (s < 0 || s >= sensors) {
      return "channel " + std::to_string(c) + " names sensor " + std::to_string(s) +
             ", but the glove has sensors 0.." + std::to_string(sensors - 1) + " (or -1: absent)";
    }
    if (used[static_cast<std::size_t>(s)]) {
      return "sensor " + std::to_string(s) + " feeds two channels (the second is " +
             std::to_string(c) + ")";
    }
    used[static_cast<std::size_t>(s)] = true;
  }
  // The two models: every channel, or all but the four DIP ones (cyberglove_raw18).
  int absent_dip = 0;
  for (const std::size_t c : kRaw18Absent) absent_dip += map[c] == -1 ? 1 : 0;
  for (std::size_t c = 0; c < map.size(); ++c) {
    const bool dip = std::find(kRaw18Absent.begin(), kRaw18Absent.end(), c) != kRaw18Absent.end();
    if (map[c] == -1 && !dip) {
      return "channel " + std::to_string(c) +
             " is -1 (absent), but only the DIP channels 8, 12, 16 and 20 may be (a glove "
             "without them is cyberglove_raw18)";
    }
  }
  if (absent_dip != 0 && absent_dip != 4) {
    return std::to_string(absent_dip) +
           " of the DIP channels 8, 12, 16 and 20 are -1 (absent): all four or none";
  }
  return {};
}

GloveKind channel_map_model(const ChannelMap& map) {
  return map[kRaw18Absent[0]] == -1 ? GloveKind::kCyberGloveRaw18 : GloveKind::kCyberGloveRaw22;
}

std::vector<double> to_channels(const CyberGloveRecord& record, const ChannelMap& map) {
  std::vector<double> out;
  out.reserve(kProjectChannels);
  for (std::size_t c = 0; c < map.size(); ++c) {
    const int s = map[c];
    if (s < 0) continue;  // a channel this glove lacks: not in its model's sample
    // The record's length is the glove's sensor count, which the map was checked against.
    out.push_back(static_cast<std::size_t>(s) < record.sensors.size()
                      ? static_cast<double>(record.sensors[static_cast<std::size_t>(s)])
                      : 0.0);
  }
  return out;
}

}  // namespace teleop::gloves
