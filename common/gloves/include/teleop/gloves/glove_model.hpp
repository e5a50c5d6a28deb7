#pragma once
// The glove models a sample on teleop/glove can be, and the one check of a sample's values
// against its model (range, finiteness, count) that every glove source makes before it
// publishes: the serial CyberGlove, the glove datagram, the replay of a session and the
// synthetic operators (teleop-glove), and the session reader that teleop-record --inspect
// and the replay use (docs/glove-udp.md, "Glove models"). The mapper checks again on its
// side; this check is the first line, so that nothing a model cannot hold is ever published.
// Pure code.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <optional>
#include <string>
#include <string_view>

namespace teleop::gloves {

/// The glove models, in the order of the IDL's GloveModel (idl/teleop.idl). A sensor a glove
/// lacks is said by its model, never by a value: no value of any model means "absent".
enum class GloveKind : std::uint8_t {
  kCyberGloveRaw22 = 0,  // 22 raw sensor counts 1..255, the project's 22 channels
  kJointAngles20 = 1,    // 20 joint angles in rad, each at most 2 pi in magnitude
  kCyberGloveRaw18 = 2,  // 18 raw sensor counts 1..255: the 22 channels but the four finger
                         // DIP ones (kRaw18Absent), in channel order (kRaw18Channels)
};

/// What a model's sample holds.
struct GloveModelSpec {
  const char* name;       // as session files write it: cyberglove_raw22, joint_angles20,
                          // cyberglove_raw18
  std::size_t count;      // values a sample holds, exactly
  double min;             // the smallest value (inclusive)
  double max;             // the largest value (inclusive)
  const char* expected;   // the range in words, for a message
};

/// The project channels (docs/mapping.md, 0..21) an 18-sensor CyberGlove lacks: the index,
/// middle, ring and little DIP sensors (i, m, q and the little finger's).
inline constexpr std::array<std::size_t, 4> kRaw18Absent{8, 12, 16, 20};
/// The project channel of each value of a cyberglove_raw18 sample: value k is channel
/// kRaw18Channels[k].
inline constexpr std::array<std::size_t, 18> kRaw18Channels{0,  1,  2,  3,  4,  5,  6,  7,  9,
                                                            10, 11, 13, 14, 15, 17, 18, 19, 21};

const GloveModelSpec& glove_model(GloveKind kind);
/// The model whose name is `name` (a session file's model column), or nullopt.
std::optional<GloveKind> glove_kind_from_name(std::string_view name);

/// Why `values` are not a sample of `kind` ("value 3 is nan (expected a raw count 1..255)",
/// "19 values (expected 22 for cyberglove_raw22)"), or empty when they are one. NaN,
/// infinities, subnormal numbers below the range and anything outside it are refused.
std::string check_glove_values(GloveKind kind, std::span<const double> values);

}  // namespace teleop::gloves
