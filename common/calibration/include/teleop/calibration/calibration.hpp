#pragma once
// Per-user glove calibration (paper 1, Section III-A: each channel's real range x_min..x_max,
// found from the user moving through the whole hand workspace). Pure code: the protocol a
// user follows, and the ranges computed robustly from the samples recorded meanwhile.
// File format and workflow: docs/calibration.md.

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "teleop/mapping/sah.hpp"

namespace teleop::calibration {

/// One step of the calibration protocol, prompted to the user and played by the synthetic
/// operator (teleop::synthetic::SyntheticCalibration).
struct Step {
  const char* name;
  const char* instruction;
  double duration_s;  // s
};

/// The protocol: every flexion sensor sees a straight and a fully bent finger, every
/// abduction sensor fingers together and spread wide, and the thumb sweeps its workspace.
inline constexpr std::array<Step, 5> kProtocol{{
    {"flat", "lay the hand flat: fingers straight and together, thumb beside the index", 3.0},
    {"fist", "make a tight fist, thumb across the fingers", 3.0},
    {"spread", "open the hand and spread every finger and the thumb as wide as you can", 3.0},
    {"flex", "slowly close all fingers into a fist and open them again, twice", 4.0},
    {"thumb", "sweep the thumb in wide circles: across the palm and out to the side", 4.0},
}};
/// The protocol's length, s.
double protocol_duration_s();
/// The step at `t_s` seconds into the protocol (the last one after its end).
std::size_t step_at(double t_s);

struct Options {
  double low_percentile = 2.0;    // x_min is this percentile of a channel's readings, %
  double high_percentile = 98.0;  // x_max is this one, %
  /// A channel whose x_max - x_min is below this did not move enough to be calibrated:
  /// it keeps its previous range and is reported. Raw counts.
  double min_span = 25.0;
};

struct ChannelResult {
  mapping::Range range;    // [x_min, x_max] in raw counts, the range to use
  mapping::Range seen;     // the percentiles found, raw counts
  bool moved = true;       // false: span below min_span, `range` is the previous one
  /// The glove lacks this channel (no value of its samples is this channel's, as an
  /// 18-sensor CyberGlove's DIP channels): `range` is the previous one, `seen` too, and
  /// `moved` false.
  bool absent = false;
};

struct Result {
  std::vector<ChannelResult> channels;
  std::size_t samples = 0;
  /// The channels that did not move enough (kept their previous range), absent ones not.
  std::vector<std::size_t> unmoved() const;
  /// The channels the glove lacks (kept their previous range).
  std::vector<std::size_t> absent() const;
  std::vector<mapping::Range> ranges() const;
};

/// Computes each channel's range from `samples`. `channels`: the channel of each value of a
/// sample (value k is channel channels[k], each below previous.size(), none twice), as the
/// glove's model says (gloves::kRaw18Channels for an 18-sensor CyberGlove); a channel no
/// value is of is absent and keeps its previous range. Empty: every sample holds all
/// previous.size() channels in order. Samples of another width or with a non-finite value
/// are skipped (counted out of `samples`). @throws teleop::Error when no usable sample is
/// left, or the options or `channels` are bad.
Result compute(const std::vector<std::vector<double>>& samples,
               const std::vector<mapping::Range>& previous, const Options& options = {},
               const std::vector<std::size_t>& channels = {});

/// Where the calibration came from, written into the file.
struct Provenance {
  std::string user;
  std::string source;  // e.g. "live teleop/glove, domain 0" or "session /data/s1"
};

/// Writes `result` as a calibration file (tmp + rename: never half-written).
/// @throws teleop::Error naming the path.
void write_file(const std::string& path, const Result& result, const Options& options,
                const Provenance& provenance);

}  // namespace teleop::calibration
