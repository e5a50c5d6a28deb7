#pragma once
// The CyberGlove's serial protocol (CyberGlove II/III and their interface unit, binary mode),
// as docs/cyberglove.md describes it with the source of each fact. Pure code: bytes in,
// records and replies out; no file descriptor, no clock.
//
// Everything the glove sends ends in a NUL (0x00), and no byte before it may be 0: a sensor
// byte is 1..255, a reply's value is never 0. So the stream is split into frames at each
// NUL, and each frame is judged on its own:
//   record:      'G' or 'S', N sensor bytes, [status byte if 'U' is on], ['e' code]..., NUL
//   query reply: '?', LETTER, value byte(s), NUL
//   set reply:   LETTER, NUL
// A byte lost or garbled on the line makes at most the frames around it the wrong length or
// header: they are dropped and counted, and the next NUL is in step again. The protocol has
// no checksum: a flipped bit inside a sensor byte is not visible to any driver.

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "teleop/gloves/glove_model.hpp"

namespace teleop::gloves {

inline constexpr std::uint8_t kNul = 0x00;
inline constexpr std::uint8_t kCtrlC = 0x03;  // stops a stream or the command in progress
/// The project's CyberGlove channels: 22 (docs/mapping.md, Fig. 3 ids a..u and the wrist),
/// each a raw count 1..255. A glove without the finger DIP sensors gives the other 18
/// (glove_model.hpp's cyberglove_raw18): absence is its model's, never a value.
inline constexpr std::size_t kProjectChannels = 22;
/// The longest frame a CyberGlove sends: header, 22 sensors, a 5-byte time stamp, the status
/// byte and two error pairs. A longer run without a NUL is line noise.
inline constexpr std::size_t kMaxFrame = 1 + 22 + 5 + 1 + 4;

/// Splits a byte stream into NUL-terminated frames (the NUL not included). Bytes before the
/// first NUL after a (re)start may be the tail of a frame sent earlier: they come out as a
/// frame like any other, and the record parser drops it if it is not whole.
class FrameSplitter {
 public:
  /// Appends the frames completed by `bytes` to `out`.
  void feed(std::span<const std::uint8_t> bytes, std::vector<std::vector<std::uint8_t>>& out);
  /// Forgets a partial frame (after a reconnect or a flush).
  void reset() { partial_.clear(); }
  /// Runs longer than kMaxFrame without a NUL, thrown away.
  std::uint64_t overlong() const { return overlong_; }

 private:
  std::vector<std::uint8_t> partial_;
  bool discarding_ = false;  // inside an overlong run: drop until the next NUL
  std::uint64_t overlong_ = 0;
};

/// One record as the glove sent it.
struct CyberGloveRecord {
  std::vector<std::uint8_t> sensors;  // the glove's own order (docs/cyberglove.md), 1..255
  std::optional<std::uint8_t> status;  // the status byte, when 'U 1' is on
  bool glove_error = false;   // "eg" in the tail: the glove is not plugged into its unit
  bool sample_error = false;  // "es": the unit sampled too fast
  /// False when the glove says it is out of its interface unit (status bit 0 clear, or "eg"):
  /// the sensor bytes then mean nothing.
  bool glove_in() const;
};

/// Why a frame is not a record.
enum class FrameProblem { kNone, kHeader, kLength, kTail };
struct RecordParse {
  std::optional<CyberGloveRecord> record;
  FrameProblem problem = FrameProblem::kNone;
};

/// A frame as a record of `sensors` sensor bytes, with a status byte when `status_byte`.
/// Anything else (another length, another first byte, an unknown tail) is a problem.
RecordParse parse_record(std::span<const std::uint8_t> frame, int sensors, bool status_byte);

/// The value of a reply to "?LETTER" with `value_bytes` value bytes; nullopt for any other
/// frame (a record still in flight, another reply).
std::optional<std::vector<std::uint8_t>> parse_query_reply(std::span<const std::uint8_t> frame,
                                                          char letter, std::size_t value_bytes);
/// True for the reply to a set command LETTER (its echo).
bool is_set_reply(std::span<const std::uint8_t> frame, char letter);
/// The error a frame reports ("e?" unknown command, "en" bad number, "eg" no glove...), or
/// nullopt when it is not an error reply.
std::optional<char> error_reply(std::span<const std::uint8_t> frame);
/// What an error code means, for a log line.
std::string error_meaning(char code);

/// The command bytes. The sample period of the stream is w1 * w2 / 115200 s (T's two words,
/// high byte first); stream_period_command picks them for a rate in Hz.
std::vector<std::uint8_t> query_command(char letter);                     // '?', letter
std::vector<std::uint8_t> set_command(char letter, std::uint8_t value);   // letter, value
std::vector<std::uint8_t> stream_period_command(double rate_hz);          // 'T' w1 w2
/// The rate stream_period_command(rate_hz) really sets (the words are whole numbers).
double stream_rate_hz(double rate_hz);

/// The bytes of one record as the driver has the glove send it: the header, `sensors` sensor
/// bytes, the status byte, the NUL.
std::size_t record_bytes(int sensors);
/// The most records a second a serial line at `baud` carries (8N1: 10 bits a byte), for a
/// glove of `sensors` sensors: a rate above it cannot be reached, whatever the glove is set to.
double line_record_rate_hz(int baud, int sensors);

/// Which sensor of the glove feeds each of the project's 22 channels: map[c] is the glove's
/// sensor index (its record order), or -1 when the glove has no such sensor. Only the four
/// finger DIP channels (kRaw18Absent) may be -1, all four or none.
using ChannelMap = std::array<int, kProjectChannels>;
/// The documented map for an 18- or 22-sensor glove (docs/cyberglove.md, "Channels").
/// @throws teleop::Error for another count.
ChannelMap default_channel_map(int sensors);
/// Checks a configured map against the glove's count: every entry -1 or a sensor index below
/// `sensors`, no sensor used twice, -1 on all four DIP channels or on none and nowhere else.
/// Returns the problem, empty when the map is good.
std::string check_channel_map(const ChannelMap& map, int sensors);
/// The model of the samples a (checked) map gives: cyberglove_raw18 when it lacks the DIP
/// channels, cyberglove_raw22 otherwise.
GloveKind channel_map_model(const ChannelMap& map);
/// The channels of a record as a sample of channel_map_model(map): 22 raw counts, or the 18
/// channels the map feeds, in channel order.
std::vector<double> to_channels(const CyberGloveRecord& record, const ChannelMap& map);

}  // namespace teleop::gloves
