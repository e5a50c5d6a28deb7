// The one CSV reader: fields, numbers with their ranges, a byte order mark, a file cut
// mid-line, and messages that name file, line and column and never contradict themselves.

#include "teleop/csv/csv.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <streambuf>

#include "teleop/core/error.hpp"

namespace teleop::csv {
namespace {

std::string write_file(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + std::to_string(::getpid()) + "_" + name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

/// All rows of `text` (read as the file "t.csv"), each row's fields.
std::vector<std::vector<std::string>> rows_of(const std::string& text, std::size_t* cut = nullptr) {
  std::istringstream in(text);
  Reader r(in, "t.csv");
  std::vector<std::vector<std::string>> out;
  while (const Row* row = r.next()) {
    std::vector<std::string> f;
    for (std::size_t i = 0; i < row->size(); ++i) f.push_back(row->text(i));
    out.push_back(f);
  }
  if (cut != nullptr) *cut = r.cut_line();
  return out;
}

std::string error_of(const std::string& text) {
  try {
    std::istringstream in(text);
    Reader r(in, "t.csv");
    while (const Row* row = r.next()) {
      for (std::size_t i = 0; i < row->size(); ++i) {
        if (r.columns()[i] == "i") (void)row->number<std::int64_t>(i);
        if (r.columns()[i] == "u") (void)row->number<std::uint64_t>(i);
        if (r.columns()[i] == "d") (void)row->number<double>(i);
        if (r.columns()[i] == "f") (void)row->finite(i);
      }
    }
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Csv, QuotesFieldsWithCommasAndQuotesAndSplitsThemBack) {
  std::string line;
  append_text(line, "plain");
  line += ',';
  append_text(line, "mapper@lab,\"B\"");
  line += ',';
  append_text(line, "");
  EXPECT_EQ(line, "plain,\"mapper@lab,\"\"B\"\"\",");
  std::string error;
  const auto fields = split_line(line, error);
  ASSERT_TRUE(fields) << error;
  EXPECT_EQ(*fields, (std::vector<std::string>{"plain", "mapper@lab,\"B\"", ""}));
}

TEST(Csv, TurnsLineBreaksInTextIntoSpacesSoARecordStaysOnOneLine) {
  std::string line;
  append_text(line, "a\nb\rc");
  EXPECT_EQ(line, "a b c");
}

TEST(Csv, RejectsAnUnterminatedQuoteAndTextAfterAClosingQuote) {
  std::string error;
  EXPECT_FALSE(split_line("a,\"bc", error));
  EXPECT_EQ(error, "unterminated quoted field");
  EXPECT_FALSE(split_line("\"a\"b,c", error));
  EXPECT_EQ(error, "text after a closing quote");
}

TEST(Csv, NumbersReadBackAsTheSameDouble) {
  int seed{42};
  std::mt19937_64 rng(static_cast<std::uint64_t>(seed));
  std::uniform_real_distribution<double> any(-1e6, 1e6);
  for (int i = 0; i < 10000; ++i) {
    const double v = any(rng) * std::pow(10.0, static_cast<double>(i % 20) - 10.0);
    std::string s;
    append_number(s, v);
    double back = 0.0;
    ASSERT_TRUE(parse_field(s, back)) << s;
    ASSERT_EQ(back, v) << s;
  }
  std::string s;
  append_number(s, std::numeric_limits<std::int64_t>::min());
  std::int64_t back = 0;
  ASSERT_TRUE(parse_field(s, back));
  EXPECT_EQ(back, std::numeric_limits<std::int64_t>::min());
}

TEST(Csv, ParsesOnlyWholeFieldsAndTellsOutOfRangeApart) {
  double d = 0.0;
  EXPECT_EQ(parse_number("", d), ParseStatus::kNotANumber);
  EXPECT_EQ(parse_number("1.5x", d), ParseStatus::kNotANumber);
  EXPECT_EQ(parse_number(" 1.5", d), ParseStatus::kNotANumber);
  EXPECT_EQ(parse_number("1e999", d), ParseStatus::kOutOfRange);
  std::uint64_t u = 0;
  EXPECT_EQ(parse_number("-1", u), ParseStatus::kNotANumber);
  std::int64_t i = 0;
  EXPECT_EQ(parse_number("9223372036854775807", i), ParseStatus::kOk);
  EXPECT_EQ(i, std::numeric_limits<std::int64_t>::max());
  EXPECT_EQ(parse_number("9223372036854775808", i), ParseStatus::kOutOfRange);
  EXPECT_EQ(i, std::numeric_limits<std::int64_t>::max());  // untouched on failure
}

std::string open_error(const std::string& path) {
  try {
    Reader r(path);
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Reader, SaysWhyAFileCannotBeOpened) {
  const std::string base = ::testing::TempDir() + "/" + std::to_string(::getpid()) + "_open_";
  const std::string missing = base + "missing.csv";
  std::filesystem::remove(missing);
  EXPECT_EQ(open_error(missing), missing + ": cannot open the file (No such file or directory)");
  // A link to itself, and one whose target is gone.
  const std::string loop = base + "loop.csv", dangling = base + "dangling.csv";
  std::filesystem::remove(loop);
  std::filesystem::remove(dangling);
  std::filesystem::create_symlink(loop, loop);
  std::filesystem::create_symlink(missing, dangling);
  EXPECT_EQ(open_error(loop), loop + ": cannot open the file (Too many levels of symbolic links)");
  EXPECT_EQ(open_error(dangling), dangling + ": cannot open the file (No such file or directory)");
  std::filesystem::remove(loop);
  std::filesystem::remove(dangling);
}

TEST(Reader, SaysPermissionDeniedForAFileItMayNotRead) {
  const std::string locked = write_file("locked.csv", "a\n1\n");
  ASSERT_EQ(::chmod(locked.c_str(), 0), 0);
  std::string got;
  if (::geteuid() != 0) {
    got = open_error(locked);
  } else {
    // Root opens a file of mode 000: the reader runs in a child as the user nobody.
    int fds[2];
    ASSERT_EQ(::pipe(fds), 0);
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      ::close(fds[0]);
      const std::string e = ::setgid(65534) == 0 && ::setuid(65534) == 0
                                ? open_error(locked)
                                : std::string("(could not become the user nobody)");
      (void)!::write(fds[1], e.data(), e.size());
      ::_exit(0);
    }
    ::close(fds[1]);
    char buffer[512];
    ssize_t n = 0;
    while ((n = ::read(fds[0], buffer, sizeof buffer)) > 0) {
      got.append(buffer, static_cast<std::size_t>(n));
    }
    ::close(fds[0]);
    int status = 0;
    ASSERT_EQ(::waitpid(child, &status, 0), child);
  }
  std::filesystem::remove(locked);
  EXPECT_EQ(got, locked + ": cannot open the file (Permission denied)");
}

TEST(Reader, ReadsHeaderRowsAndLineNumbersSkippingBlankLines) {
  std::istringstream in("a,b\r\n1,2\n\n3,4\n");
  Reader r(in, "t.csv");
  EXPECT_EQ(r.columns(), (std::vector<std::string>{"a", "b"}));
  const Row* row = r.next();
  ASSERT_NE(row, nullptr);
  EXPECT_EQ(row->line(), 2u);
  row = r.next();
  ASSERT_NE(row, nullptr);
  EXPECT_EQ(row->line(), 4u);
  EXPECT_EQ(row->text(1), "4");
  EXPECT_EQ(r.next(), nullptr);
  EXPECT_EQ(r.cut_line(), 0u);
  EXPECT_EQ(r.cut_message(), "");
}

TEST(Reader, SkipsAUtf8ByteOrderMarkBeforeTheHeader) {
  std::istringstream in("\xEF\xBB\xBFstamp_ns,v0\n1,2\n");
  Reader r(in, "t.csv");
  EXPECT_TRUE(r.had_bom());
  EXPECT_EQ(r.columns(), (std::vector<std::string>{"stamp_ns", "v0"}));
  EXPECT_NO_THROW(r.expect_columns({"stamp_ns", "v0"}, true));
  EXPECT_EQ(rows_of("\xEF\xBB\xBF"
                    "a\n1\n")
                .size(),
            1u);
}

TEST(Reader, RefusesAUtf16FileSayingSo) {
  EXPECT_EQ(error_of("\xFF\xFE"
                     "a\0,\0b\0\n\0"),
            "t.csv:1: the file is UTF-16 (it starts with a UTF-16 byte order mark); expected "
            "UTF-8 or ASCII text");
}

TEST(Reader, ReadsAFileCutMidLineUpToItsLastWholeLineAndNamesTheCut) {
  std::size_t cut = 0;
  EXPECT_EQ(rows_of("a,b\n1,2\n3,", &cut).size(), 1u);
  EXPECT_EQ(cut, 3u);
  // A cut line that would parse is not read either: its last number may be cut short.
  EXPECT_EQ(rows_of("a,b\n1,2\n3,45", &cut).size(), 1u);
  EXPECT_EQ(cut, 3u);
  const std::string path = write_file("cut.csv", "a,b\n1,2\n3,4");
  Reader r(path);
  while (r.next() != nullptr) {
  }
  EXPECT_EQ(r.cut_message(),
            path +
                ":3: the file ends inside this line (an interrupted recording or copy); read "
                "up to line 2");
}

TEST(Reader, NamesFileLineColumnValueAndExpectation) {
  EXPECT_EQ(error_of("a,b\n1,2\n3\n"), "t.csv:3: expected 2 fields as the header has, got 1");
  EXPECT_EQ(error_of("x,i\n1,12a\n"), "t.csv:2: column 'i': got '12a', expected an integer");
  EXPECT_EQ(error_of("i\n9223372036854775808\n"),
            "t.csv:2: column 'i': got '9223372036854775808', expected an integer in "
            "[-9223372036854775808, 9223372036854775807]");
  EXPECT_EQ(error_of("u\n-1\n"), "t.csv:2: column 'u': got '-1', expected a non-negative integer");
  EXPECT_EQ(error_of("d\n1e400\n"),
            "t.csv:2: column 'd': got '1e400', expected a number within the range of a double "
            "(magnitude below 1.8e308)");
  EXPECT_EQ(error_of("d\n-1e400\n"),
            "t.csv:2: column 'd': got '-1e400', expected a number within the range of a double "
            "(magnitude below 1.8e308)");
  EXPECT_EQ(error_of("f\nnan\n"), "t.csv:2: column 'f': got 'nan', expected a finite number");
  EXPECT_EQ(error_of("d\n" + std::string(100, '7') + "x\n"),
            "t.csv:2: column 'd': got '7777777777777777777777777777777777777777...' (101 "
            "characters), expected a number");
  EXPECT_EQ(error_of(""), "t.csv:1: empty file, expected a header line");
  EXPECT_EQ(error_of("a,b"), "t.csv:1: the header line is incomplete (the file ends inside it)");
}

TEST(Reader, HeaderMessagesNameTheActualDifference) {
  const auto header_error = [](const std::string& text, std::vector<std::string> expected,
                               bool exact) -> std::string {
    std::istringstream in(text);
    Reader r(in, "t.csv");
    try {
      r.expect_columns(expected, exact);
    } catch (const Error& e) {
      return e.what();
    }
    return "(no error)";
  };
  EXPECT_EQ(header_error("stamp,v0\n", {"stamp_ns", "v0"}, true),
            "t.csv:1: column 1 should be 'stamp_ns', got 'stamp'");
  EXPECT_EQ(header_error("stamp_ns\n", {"stamp_ns", "v0"}, true),
            "t.csv:1: expected 2 columns (stamp_ns,...,v0), got 1");
  EXPECT_EQ(header_error("stamp_ns,v0,v1\n", {"stamp_ns", "v0"}, true),
            "t.csv:1: expected 2 columns (stamp_ns,...,v0), got 3");
  EXPECT_EQ(header_error("stamp_ns,v0,v1\n", {"stamp_ns", "v0"}, false), "(no error)");
}

TEST(Reader, ReportsAFileThatCannotBeOpened) {
  EXPECT_THROW(Reader{"/nonexistent/x.csv"}, Error);
  EXPECT_THROW(Reader{::testing::TempDir()}, Error);  // braces: not a declaration
}

TEST(Reader, AnUnderflowingNumberIsNotCalledTooLarge) {
  // std::from_chars says out of range for 1e-400 as for 1e400; the message tells them apart.
  double d = 0.0;
  EXPECT_EQ(parse_number("1e-400", d), ParseStatus::kOutOfRange);
  EXPECT_EQ(error_of("d\n1e-400\n"),
            "t.csv:2: column 'd': got '1e-400', expected a number within the range of a double "
            "(0, or a magnitude that does not round to 0: above 2.47e-324)");
  EXPECT_EQ(error_of("d\n-0." + std::string(400, '0') + "1\n"),
            "t.csv:2: column 'd': got '-0.0000000000000000000000000000000000000...' (404 "
            "characters), expected a number within the range of a double (0, or a magnitude "
            "that does not round to 0: above 2.47e-324)");
  // A subnormal number is a double: read, rounded as any other.
  EXPECT_EQ(parse_number("3e-324", d), ParseStatus::kOk);
  EXPECT_EQ(d, std::numeric_limits<double>::denorm_min());
  EXPECT_EQ(parse_number("2e-324", d), ParseStatus::kOutOfRange);
}

TEST(Reader, RefusesADeviceOrAFifoBeforeOpeningIt) {
  // A device such as /dev/zero would never end (not tried here: before the check it fills the
  // memory; StopsReadingAnOverlongLineAtTheLimit stands for it); opening a FIFO would wait
  // for a writer that never comes.
  const auto error = [](const std::string& path) -> std::string {
    try {
      Reader r(path);
    } catch (const Error& e) {
      return e.what();
    }
    return "(no error)";
  };
  EXPECT_EQ(error("/dev/null"),
            "/dev/null: not a regular file (a device, FIFO or socket), expected a CSV file");
  const std::string fifo = ::testing::TempDir() + "/" + std::to_string(::getpid()) + "_fifo.csv";
  std::filesystem::remove(fifo);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_EQ(error(fifo),
            fifo + ": not a regular file (a device, FIFO or socket), expected a CSV file");
  std::filesystem::remove(fifo);
  // A symbolic link is what it points to.
  const std::string link = ::testing::TempDir() + "/" + std::to_string(::getpid()) + "_link.csv";
  std::filesystem::remove(link);
  std::filesystem::create_symlink(write_file("target.csv", "a\n1\n"), link);
  EXPECT_EQ(error(link), "(no error)");
  std::filesystem::remove(link);
  std::filesystem::create_symlink("/dev/null", link);
  EXPECT_EQ(error(link),
            link + ": not a regular file (a device, FIFO or socket), expected a CSV file");
  std::filesystem::remove(link);
}

TEST(Reader, TakesLinesUpTo1MiBAndRefusesALongerOneNamingItsLine) {
  const std::string longest(kMaxLineBytes, 'x');
  EXPECT_EQ(rows_of("a\n" + longest + "\n"), (std::vector<std::vector<std::string>>{{longest}}));
  // The line break is not counted, "\r\n" neither.
  EXPECT_EQ(rows_of("a\r\n" + longest + "\r\n1\r\n").size(), 2u);
  const std::string message =
      ": line longer than 1048576 bytes, the longest a CSV line may be (is this a CSV file?)";
  EXPECT_EQ(error_of("a\n1\n" + longest + "x\n"), "t.csv:3" + message);
  EXPECT_EQ(error_of("a\n" + longest + "x"), "t.csv:2" + message);  // also a cut one
  EXPECT_EQ(error_of(longest + "x\n1\n"), "t.csv:1" + message);     // the header
  EXPECT_EQ(error_of(longest + "\r\r\n1\n"), "t.csv:1" + message);
}

/// "a\n" and then `limit` bytes without a line break, as a device such as /dev/zero gives
/// them; counts what was read of it.
class EndlessLine : public std::streambuf {
 public:
  explicit EndlessLine(std::size_t limit) : limit_(limit) {
    std::fill(std::begin(chunk_), std::end(chunk_), 'x');
    setg(header_, header_, header_ + 2);
  }
  std::size_t served() const { return served_; }

 protected:
  int_type underflow() override {
    if (served_ >= limit_) return traits_type::eof();
    served_ += sizeof chunk_;
    setg(chunk_, chunk_, chunk_ + sizeof chunk_);
    return traits_type::to_int_type(chunk_[0]);
  }

 private:
  char header_[2] = {'a', '\n'};
  char chunk_[4096];
  std::size_t limit_;
  std::size_t served_ = 0;
};

TEST(Reader, StopsReadingAnOverlongLineAtTheLimit) {
  EndlessLine source(std::size_t{64} << 20);
  std::istream in(&source);
  Reader r(in, "zero");
  try {
    (void)r.next();
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 2u);
    EXPECT_NE(std::string(e.what()).find("line longer than 1048576 bytes"), std::string::npos);
  }
  // Read up to the limit and a chunk more, not the 64 MiB of the line.
  EXPECT_LE(source.served(), kMaxLineBytes + 16384);
}

TEST(Row, APoseIsFiniteWithAUnitQuaternionAndReadAsWritten) {
  const auto pose_error = [](const std::string& row) -> std::string {
    std::istringstream in("stamp,x,y,z,qw,qx,qy,qz\n" + row + "\n");
    Reader r(in, "w.csv");
    try {
      (void)r.next()->pose(1);
    } catch (const Error& e) {
      return e.what();
    }
    return "(no error)";
  };
  std::istringstream in("stamp,x,y,z,qw,qx,qy,qz\n1,0.1,0.2,0.3,0.7071,0,0,0.7071\n");
  Reader r(in, "w.csv");
  const PoseFields p = r.next()->pose(1);
  EXPECT_EQ(p.position, (std::array<double, 3>{0.1, 0.2, 0.3}));
  // Within 1e-3 of unit (norm 0.99999), and not normalised.
  EXPECT_EQ(p.orientation, (std::array<double, 4>{0.7071, 0.0, 0.0, 0.7071}));
  EXPECT_EQ(pose_error("1,0,inf,0,1,0,0,0"),
            "w.csv:2: column 'y': got 'inf', expected a finite number");
  EXPECT_EQ(pose_error("1,0,0,0,nan,0,0,0"),
            "w.csv:2: column 'qw': got 'nan', expected a finite number");
  EXPECT_EQ(pose_error("1,0,0,0,1,0,0,1e200"),
            "w.csv:2: the quaternion (qw,qx,qy,qz) is not unit: norm 1e+200, expected 1 within "
            "0.001");
  EXPECT_EQ(pose_error("1,0,0,0,0.998,0,0,0"),
            "w.csv:2: the quaternion (qw,qx,qy,qz) is not unit: norm 0.998000, expected 1 "
            "within 0.001");
  EXPECT_EQ(pose_error("1,0,0,0,0.9991,0,0,0"), "(no error)");
}

}  // namespace
}  // namespace teleop::csv
