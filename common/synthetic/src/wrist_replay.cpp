#include "teleop/synthetic/wrist_replay.hpp"

#include "teleop/core/error.hpp"
#include "teleop/csv/csv.hpp"

namespace teleop::synthetic {
namespace {

WristCsv parse(csv::Reader& in) {
  in.expect_columns({"stamp_ns", "x", "y", "z", "qw", "qx", "qy", "qz", "deadman"}, true);
  WristCsv out;
  std::size_t last_line = 1;
  while (const csv::Row* row = in.next()) {
    ReplaySample s;
    s.stamp_ns = row->number<std::int64_t>(0);
    // The check of a session's wrist.csv too (finite, a unit quaternion within 1e-3); a
    // hand-written file's rounding is then normalised away.
    const csv::PoseFields pose = row->pose(1);
    s.position = Eigen::Vector3d(pose.position[0], pose.position[1], pose.position[2]);
    s.orientation = Eigen::Quaterniond(pose.orientation[0], pose.orientation[1],
                                       pose.orientation[2], pose.orientation[3]);
    s.orientation.normalize();
    if (row->text(8) != "0" && row->text(8) != "1") row->bad(8, "0 or 1");
    s.deadman = row->text(8) == "1";
    if (!out.samples.empty()) {
      const ReplaySample& prev = out.samples.back();
      if (s.stamp_ns <= prev.stamp_ns) {
        row->bad(0, "a stamp after line " + std::to_string(last_line) + "'s " +
                        std::to_string(prev.stamp_ns) + " (stamps strictly increase)");
      }
      // Unsigned: no overflow, however far apart two corrupt stamps are.
      const auto gap =
          static_cast<std::uint64_t>(s.stamp_ns) - static_cast<std::uint64_t>(prev.stamp_ns);
      if (gap > static_cast<std::uint64_t>(kMaxGapNs)) {
        row->bad(0, "a stamp at most 60 s after line " + std::to_string(last_line) + "'s " +
                        std::to_string(prev.stamp_ns) + " (a longer pause is a corrupt stamp)");
      }
      s.offset_ns = prev.offset_ns + static_cast<std::int64_t>(gap);
    }
    last_line = row->line();
    out.samples.push_back(s);
  }
  out.cut = in.cut_message();
  if (out.samples.empty()) {
    throw InputError(in.path(), in.cut_line() != 0 ? in.cut_line() : 1,
                     in.cut_line() != 0 ? "no whole sample line after the header (the file ends "
                                          "inside this line)"
                                        : "no samples after the header");
  }
  return out;
}

}  // namespace

WristCsv parse_wrist_csv(std::istream& in, const std::string& file) {
  csv::Reader reader(in, file);
  return parse(reader);
}

WristCsv load_wrist_csv(const std::string& path) {
  csv::Reader reader(path);
  return parse(reader);
}

}  // namespace teleop::synthetic
