// The wrist replay CSV: what it reads, and the line-numbered error for each malformed input.

#include "teleop/synthetic/wrist_replay.hpp"

#include <gtest/gtest.h>

#include <sstream>

#include "teleop/core/error.hpp"

namespace teleop::synthetic {
namespace {

const std::string kHeader = "stamp_ns,x,y,z,qw,qx,qy,qz,deadman\n";

std::vector<ReplaySample> parse(const std::string& text) {
  std::istringstream in(text);
  return parse_wrist_csv(in, "wrist.csv").samples;
}

std::string error_of(const std::string& text) {
  try {
    (void)parse(text);
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(WristReplay, ReadsSamplesInOrderSkippingEmptyLinesAndCarriageReturns) {
  const auto s = parse(kHeader + "100,0.1,0.2,0.3,1,0,0,0,1\r\n\n200,0.4,0.5,0.6,0,1,0,0,0\n");
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].stamp_ns, 100);
  EXPECT_EQ(s[0].position, Eigen::Vector3d(0.1, 0.2, 0.3));
  EXPECT_TRUE(s[0].deadman);
  EXPECT_EQ(s[1].orientation.coeffs(), Eigen::Quaterniond(0, 1, 0, 0).coeffs());
  EXPECT_FALSE(s[1].deadman);
}

TEST(WristReplay, NamesTheFileLineAndColumnOfEachProblem) {
  EXPECT_EQ(error_of(""), "wrist.csv:1: empty file, expected a header line");
  EXPECT_EQ(error_of("t,x\n"), "wrist.csv:1: expected 9 columns (stamp_ns,...,deadman), got 2");
  EXPECT_EQ(error_of("t,x,y,z,qw,qx,qy,qz,deadman\n"),
            "wrist.csv:1: column 1 should be 'stamp_ns', got 't'");
  EXPECT_EQ(error_of(kHeader), "wrist.csv:1: no samples after the header");
  EXPECT_EQ(error_of(kHeader + "1,0,0,0,1,0,0,0\n"),
            "wrist.csv:2: expected 9 fields as the header has, got 8");
  EXPECT_EQ(error_of(kHeader + "1.5,0,0,0,1,0,0,0,1\n"),
            "wrist.csv:2: column 'stamp_ns': got '1.5', expected an integer");
  EXPECT_EQ(error_of(kHeader + "1,0,nan,0,1,0,0,0,1\n"),
            "wrist.csv:2: column 'y': got 'nan', expected a finite number");
  EXPECT_EQ(error_of(kHeader + "1,0,0,0,1,0,0,0,1\n2,0,0,0,1,0,x,0,1\n"),
            "wrist.csv:3: column 'qy': got 'x', expected a number");
  EXPECT_EQ(error_of(kHeader + "1,0,0,0,2,0,0,0,1\n"),
            "wrist.csv:2: the quaternion (qw,qx,qy,qz) is not unit: norm 2.000000, expected 1 "
            "within 0.001");
  EXPECT_EQ(error_of(kHeader + "1,0,0,0,1,0,0,0,yes\n"),
            "wrist.csv:2: column 'deadman': got 'yes', expected 0 or 1");
  EXPECT_EQ(error_of(kHeader + "5,0,0,0,1,0,0,0,1\n5,0,0,0,1,0,0,0,1\n"),
            "wrist.csv:3: column 'stamp_ns': got '5', expected a stamp after line 2's 5 (stamps "
            "strictly increase)");
}

TEST(WristReplay, RefusesAStampThatWouldMakeTheReplayWaitLongerThanAMinute) {
  EXPECT_EQ(error_of(kHeader + "1,0,0,0,1,0,0,0,1\n9223372036854775807,0,0,0,1,0,0,0,1\n"),
            "wrist.csv:3: column 'stamp_ns': got '9223372036854775807', expected a stamp at "
            "most 60 s after line 2's 1 (a longer pause is a corrupt stamp)");
  EXPECT_EQ(error_of(kHeader + "-9223372036854775808,0,0,0,1,0,0,0,1\n1,0,0,0,1,0,0,0,1\n"),
            "wrist.csv:3: column 'stamp_ns': got '1', expected a stamp at most 60 s after line "
            "2's -9223372036854775808 (a longer pause is a corrupt stamp)");
  const auto s = parse(kHeader + "100,0,0,0,1,0,0,0,1\n60000000100,0,0,0,1,0,0,0,1\n");
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[1].offset_ns, 60'000'000'000);
}

TEST(WristReplay, ReadsAFileCutMidLineUpToItsLastWholeLineAndSaysWhere) {
  std::istringstream in(kHeader + "1,0,0,0,1,0,0,0,1\n2,0,0,0,1,0,0,0,");
  const WristCsv csv = parse_wrist_csv(in, "wrist.csv");
  EXPECT_EQ(csv.samples.size(), 1u);
  EXPECT_EQ(csv.cut,
            "wrist.csv:3: the file ends inside this line (an interrupted recording or copy); "
            "read up to line 2");
}

TEST(WristReplay, SkipsAByteOrderMark) {
  EXPECT_EQ(parse("\xEF\xBB\xBF" + kHeader + "1,0,0,0,1,0,0,0,1\n").size(), 1u);
}

TEST(WristReplay, ReportsAFileThatCannotBeOpened) {
  try {
    (void)load_wrist_csv("/nonexistent/wrist.csv");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(),
                 "/nonexistent/wrist.csv: cannot open the file (No such file or directory)");
  }
  // A device or a FIFO is refused before it is opened (it could be endless, or block).
  try {
    (void)load_wrist_csv("/dev/null");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(),
                 "/dev/null: not a regular file (a device, FIFO or socket), expected a CSV file");
  }
}

TEST(WristReplay, NormalisesAQuaternionWithinTheToleranceAndRefusesOneOutsideIt) {
  // The check of a session's wrist.csv too (csv::Row::pose); the replay then normalises.
  const auto s = parse(kHeader + "1,0,0,0,0.9995,0,0,0,1\n");
  ASSERT_EQ(s.size(), 1u);
  EXPECT_DOUBLE_EQ(s[0].orientation.w(), 1.0);
  EXPECT_EQ(error_of(kHeader + "1,0,0,0,0.998,0,0,0,1\n"),
            "wrist.csv:2: the quaternion (qw,qx,qy,qz) is not unit: norm 0.998000, expected 1 "
            "within 0.001");
  EXPECT_EQ(error_of(kHeader + "1,inf,0,0,1,0,0,0,1\n"),
            "wrist.csv:2: column 'x': got 'inf', expected a finite number");
}

}  // namespace
}  // namespace teleop::synthetic
