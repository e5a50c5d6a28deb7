// Waypoint files (docs/waypoints.md): what teleop-waypoints writes and a mapping config names
// with gesture.waypoints_file. Exact error texts for each rule, and a write-read round trip.

#include <gtest/gtest.h>

#include <string>

#include "teleop/config/learned_config.hpp"
#include "teleop/config/mapping_config.hpp"
#include "teleop/core/error.hpp"
#include "temp_dir.hpp"

namespace teleop::config {
namespace {

/// Every value distinct and on no decimal grid: a round trip must keep every bit.
gesture::Waypoints odd_waypoints() {
  gesture::Waypoints w{};
  for (std::size_t g = 0; g < gesture::kGestures; ++g) {
    for (std::size_t r = 0; r < gesture::kWaypoints; ++r) {
      for (std::size_t m = 0; m < gesture::kMotors; ++m) {
        w[g][r][m] = static_cast<double>(g * 100 + r * 12 + m) / 311.0;
      }
    }
  }
  return w;
}

class WaypointsFile : public test::TempDirTest {
 protected:
  std::string error_of(const std::string& mapping_text) {
    const std::string path = write_file("mapping.yaml", mapping_text);
    try {
      (void)load_mapping_config(path);
    } catch (const ConfigError& e) {
      return std::string(e.what()).substr(dir_.string().size() + 1);
    }
    return "(no error)";
  }
  std::string waypoint_error_of(const std::string& text) {
    const std::string path = write_file("wp.yaml", text);
    try {
      (void)load_waypoints_file(path);
    } catch (const ConfigError& e) {
      return std::string(e.what()).substr(dir_.string().size() + 1);
    }
    return "(no error)";
  }
};

TEST_F(WaypointsFile, WrittenTextReadsBackAsTheSameDoubles) {
  const std::string path =
      write_file("wp.yaml", waypoints_file_text(odd_waypoints(), "a comment\n\nsecond line"));
  EXPECT_EQ(load_waypoints_file(path), odd_waypoints());
}

TEST_F(WaypointsFile, TextStartsWithTheCommentAndNamesEachLevel) {
  const std::string text = waypoints_file_text(gesture::default_adapt_waypoints(), "one\n\ntwo");
  EXPECT_EQ(
      text.rfind("# one\n#\n# two\ngesture:\n  waypoints:\n    power:\n      - [0.1, 0.125,", 0),
      0u)
      << text;
  EXPECT_NE(text.find("0.357]   # p = 1\n"), std::string::npos) << text;
  EXPECT_NE(text.find("]   # p = 0.6\n"), std::string::npos) << text;
}

TEST_F(WaypointsFile, AMappingConfigUsesTheFileItNamesRelativeToItsFolder) {
  write_file("hand_wp.yaml", waypoints_file_text(odd_waypoints(), ""));
  const std::string mapping =
      write_file("mapping.yaml", "gesture: {waypoints_file: hand_wp.yaml}\n");
  const MappingConfig c = load_mapping_config(mapping);
  EXPECT_EQ(c.learned.waypoints, odd_waypoints());
  EXPECT_EQ(c.learned.waypoints_file, (dir_ / "hand_wp.yaml").string());
  EXPECT_EQ(c.learned.gesture_model, LearnedMappingConfig{}.gesture_model);
}

TEST_F(WaypointsFile, InlineRowsLeaveNoWaypointFileNamed) {
  EXPECT_EQ(load_mapping_config(write_file("m.yaml", "gesture: {}\n")).learned.waypoints_file, "");
}

TEST_F(WaypointsFile, RowsAndAFileTogetherAreRefused) {
  write_file("hand_wp.yaml", waypoints_file_text(odd_waypoints(), ""));
  EXPECT_EQ(error_of("gesture:\n  waypoints_file: hand_wp.yaml\n  waypoints: {}\n"),
            "mapping.yaml: gesture.waypoints_file: got gesture.waypoints too, expected either "
            "gesture.waypoints_file or gesture.waypoints, not both");
}

TEST_F(WaypointsFile, AnEmptyPathIsRefused) {
  EXPECT_EQ(error_of("gesture: {waypoints_file: ''}\n"),
            "mapping.yaml: gesture.waypoints_file: got '', expected a waypoint file's path");
}

TEST_F(WaypointsFile, AMissingFileIsNamedAsTheMappingFilesKey) {
  EXPECT_EQ(error_of("gesture: {waypoints_file: nowhere.yaml}\n"),
            "mapping.yaml: gesture.waypoints_file: got 'nowhere.yaml', expected a waypoint file: " +
                (dir_ / "nowhere.yaml").string() +
                ": cannot open the file (No such file or directory)");
}

TEST_F(WaypointsFile, AWaypointFileDoesNotNameAnother) {
  write_file("other.yaml", waypoints_file_text(odd_waypoints(), ""));
  EXPECT_EQ(waypoint_error_of("gesture: {waypoints_file: other.yaml}\n"),
            "wp.yaml: gesture.waypoints: got nothing, expected a mapping of power, semi-power and "
            "precision");
}

TEST_F(WaypointsFile, AFileMissingAGestureIsRefused) {
  EXPECT_EQ(waypoint_error_of("gesture:\n  waypoints:\n    power: [" + std::string() + "]\n"),
            "wp.yaml: gesture.waypoints.power: got a list of 0, expected a list of 6 lists");
  std::string two = waypoints_file_text(odd_waypoints(), "");
  two = two.substr(0, two.find("    precision:"));
  EXPECT_EQ(waypoint_error_of(two),
            "wp.yaml: gesture.waypoints.precision: got nothing, expected a list of 6 lists (a "
            "waypoint file holds every gesture's waypoints)");
}

TEST_F(WaypointsFile, AFileWithoutTheWaypointsIsRefused) {
  EXPECT_EQ(waypoint_error_of("hybrid: {}\n"),
            "wp.yaml: gesture: got nothing, expected a mapping with the key waypoints (a waypoint "
            "file)");
  EXPECT_EQ(waypoint_error_of("gesture: {}\n"),
            "wp.yaml: gesture.waypoints: got nothing, expected a mapping of power, semi-power and "
            "precision");
}

TEST_F(WaypointsFile, OtherKeysAreRefused) {
  const std::string text = waypoints_file_text(odd_waypoints(), "");
  EXPECT_EQ(waypoint_error_of(text + "hand: adapt\n"),
            "wp.yaml: hand: got an unknown key, expected one of the documented keys");
  EXPECT_EQ(
      waypoint_error_of("gesture:\n  model: x.model\n" + text.substr(text.find("  waypoints:"))),
      "wp.yaml: gesture.model: got an unknown key, expected one of the documented keys");
}

TEST_F(WaypointsFile, AValueOutsideZeroToOneIsNamedInTheWaypointFile) {
  std::string text = waypoints_file_text(gesture::default_adapt_waypoints(), "");
  text.replace(text.find("0.357]   # p = 1\n"), 5, "1.357");
  write_file("hand_wp.yaml", text);
  EXPECT_EQ(error_of("gesture: {waypoints_file: hand_wp.yaml}\n"),
            "mapping.yaml: gesture.waypoints_file: got 'hand_wp.yaml', expected a waypoint file: " +
                (dir_ / "hand_wp.yaml").string() +
                ": gesture.waypoints.precision[5][11]: got '1.357', expected a number in [0, 1]");
}

}  // namespace
}  // namespace teleop::config
