#pragma once
// A recorded operator wrist, for teleop-tracker --source replay. The file is CSV, read by
// the project's one CSV reader (teleop/csv/csv.hpp: a byte order mark skipped, blank lines
// skipped, a last line cut mid-write read up to the line before and reported):
//
//   stamp_ns,x,y,z,qw,qx,qy,qz,deadman
//   1700000000000000000,0.30,0.00,1.00,1,0,0,0,1
//
// one sample a line: stamp_ns an integer (ns; any epoch, strictly increasing and at most
// kMaxGapNs after the previous line: the replay keeps the recorded spacing, and a longer
// pause is a corrupt stamp, not a tracker pausing), the wrist position in m and its
// orientation as a unit quaternion (w first) in the tracker frame, deadman 0 (released) or
// 1 (held). Any other content fails the whole load, naming the file, line and column.

#include <Eigen/Geometry>
#include <cstdint>
#include <istream>
#include <string>
#include <vector>

namespace teleop::synthetic {

/// The longest pause between two samples of a wrist CSV, ns.
inline constexpr std::int64_t kMaxGapNs = 60'000'000'000;

struct ReplaySample {
  std::int64_t stamp_ns = 0;
  /// When the replay publishes it, ns after the first sample (stamp_ns - the first one's).
  std::int64_t offset_ns = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();               // m, tracker frame
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // unit
  bool deadman = false;
};

/// What a wrist CSV holds: its samples, and the line where the file was cut mid-write
/// ("FILE:LINE: ...", empty when it ended at a line break).
struct WristCsv {
  std::vector<ReplaySample> samples;
  std::string cut;
};

/// Parses the CSV text of `in`; `file` names it in errors.
/// @throws teleop::InputError "FILE:LINE: what is wrong" on any malformed content, or no
/// sample.
WristCsv parse_wrist_csv(std::istream& in, const std::string& file);
/// Opens and parses `path`. @throws teleop::Error when it cannot be read or is malformed.
WristCsv load_wrist_csv(const std::string& path);

}  // namespace teleop::synthetic
