#pragma once
// The project's one CSV reader (every file it reads: recorded sessions, teleop-map's input,
// the tracker's wrist replay) and the writing helpers of the session files.
//
// The format is the part of RFC 4180 that keeps one record on one line: comma-separated,
// one record a line ("\n" or "\r\n"), a field holding a comma or a quote is quoted with
// its quotes doubled. Unlike RFC 4180, a quoted field cannot hold a line break (the writer
// turns control characters into spaces; the reader refuses such a record as an unterminated
// quoted field), so that line numbers are record numbers and a file cut mid-write loses one
// record. The first line is the header. Reading rules, the same for every file:
//   - the path must be a regular file: a device or a FIFO is refused before it is opened
//     (`--in /dev/zero` would never end, a FIFO would block the open);
//   - a line is at most kMaxLineBytes long (its line break not counted), so that a file that
//     is not CSV fails at its first long line without being read into memory;
//   - a UTF-8 byte order mark before the header is skipped (spreadsheets write one); a
//     UTF-16 file is refused, saying so;
//   - blank lines are skipped;
//   - every row has as many fields as the header;
//   - a last line without its line break is a line cut mid-write (an interrupted recording,
//     a truncated copy): it is not read, and cut_line() names it so that the caller
//     reports it; the rows before it are read;
//   - numbers are whole fields (no spaces, no trailing text) parsed with std::from_chars;
//     an integer must fit its type, a double must be within the range of a double (a
//     magnitude below 1.8e308, and 0 or one that does not round to 0, above 2.47e-324;
//     "nan" and "inf" parse, as std::to_chars writes them; Row::finite refuses them).
// Every error is a teleop::InputError "FILE:LINE: what" naming the column, the value found
// and what was expected.

#include <array>
#include <cstddef>
#include <cstdint>
#include <fstream>
#include <istream>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace teleop::csv {

/// The longest line a Reader takes, its line break not counted: 1 MiB, about a thousand times
/// the longest row the project writes (32 doubles and a 64-character source, about 1 kB), so
/// that only a file that is not CSV reaches it.
inline constexpr std::size_t kMaxLineBytes = std::size_t{1} << 20;

// ---- Writing ----

/// Appends `field` to `line`, quoted if it needs to be; control characters (line breaks)
/// become spaces so that a record stays on one line. Adds no separator.
void append_text(std::string& line, std::string_view field);
/// Appends `v` in the shortest form that reads back as the same double ("nan", "inf" as
/// std::to_chars writes them).
void append_number(std::string& line, double v);
void append_number(std::string& line, std::int64_t v);
void append_number(std::string& line, std::uint64_t v);

// ---- Fields ----

/// Splits one line (without its line break) into fields. Empty optional and `error` set on
/// an unterminated quote or text after a closing quote.
std::optional<std::vector<std::string>> split_line(std::string_view line, std::string& error);

enum class ParseStatus { kOk, kNotANumber, kOutOfRange };
/// Strict parsing of a whole field (no spaces, no trailing text) with std::from_chars.
[[nodiscard]] ParseStatus parse_number(std::string_view field, double& out);
[[nodiscard]] ParseStatus parse_number(std::string_view field, std::int64_t& out);
[[nodiscard]] ParseStatus parse_number(std::string_view field, std::uint64_t& out);
[[nodiscard]] ParseStatus parse_number(std::string_view field, int& out);
/// parse_number(...) == kOk.
template <typename T>
[[nodiscard]] bool parse_field(std::string_view field, T& out) {
  return parse_number(field, out) == ParseStatus::kOk;
}

// ---- Reading ----

class Reader;

/// How far from 1 the norm of a recorded unit quaternion may be: 1e-3, as the wrist mapping
/// accepts one (teleop/mapping/wrist.hpp); a file rounding its numbers stays well within it.
inline constexpr double kUnitQuaternionTolerance = 1e-3;

/// A position and an orientation as a row holds them (x,y,z then qw,qx,qy,qz), as read.
struct PoseFields {
  std::array<double, 3> position{};
  std::array<double, 4> orientation{};  // w, x, y, z
};

/// One row of a Reader: its fields and line, and typed access that names file, line and
/// column on a bad field. Valid until the reader's next call to next().
class Row {
 public:
  std::size_t line() const { return line_; }
  std::size_t size() const { return fields_.size(); }
  const std::string& text(std::size_t col) const { return fields_[col]; }
  /// The field as a number of type T (double, std::int64_t, std::uint64_t, int).
  /// @throws teleop::InputError "FILE:LINE: column 'NAME': got 'VALUE', expected ..."
  template <typename T>
  T number(std::size_t col) const {
    T v{};
    const ParseStatus s = parse_number(fields_[col], v);
    if (s != ParseStatus::kOk) bad_number(col, s, v);
    return v;
  }
  /// A number that must be finite (not nan, not inf).
  double finite(std::size_t col) const;
  /// Columns first..first+6 as a pose: three finite numbers (the position), then four finite
  /// numbers w, x, y, z whose norm is 1 within kUnitQuaternionTolerance, returned as read
  /// (not normalised: a replay publishes what was recorded). The one check of every file
  /// that holds a wrist pose, the tracker's wrist CSV and a session's wrist.csv.
  /// @throws teleop::InputError "FILE:LINE: column 'NAME': got 'VALUE', expected a finite
  /// number", or "FILE:LINE: the quaternion (qw,qx,qy,qz) is not unit: norm N, expected 1
  /// within 0.001" (the columns' own names).
  PoseFields pose(std::size_t first) const;
  /// @throws teleop::InputError "FILE:LINE: column 'NAME': got 'VALUE', expected EXPECTED"
  [[noreturn]] void bad(std::size_t col, std::string_view expected) const;
  /// @throws teleop::InputError "FILE:LINE: WHAT"
  [[noreturn]] void fail(const std::string& what) const;

 private:
  friend class Reader;
  // The expectation a message names, by type (the last argument only selects it).
  [[noreturn]] void bad_number(std::size_t col, ParseStatus s, double) const;
  [[noreturn]] void bad_number(std::size_t col, ParseStatus s, std::int64_t) const;
  [[noreturn]] void bad_number(std::size_t col, ParseStatus s, std::uint64_t) const;
  [[noreturn]] void bad_number(std::size_t col, ParseStatus s, int) const;

  const Reader* reader_ = nullptr;
  std::vector<std::string> fields_;
  std::size_t line_ = 0;
};

/// Reads a CSV file row by row, following the rules at the top of this file.
class Reader {
 public:
  /// Opens `path` and reads its header line.
  /// @throws teleop::Error when the file cannot be opened, is a folder or is not a regular
  /// file ("PATH: not a regular file ..."); teleop::InputError "PATH:1: ..." when it is
  /// empty, UTF-16, its header is cut or longer than kMaxLineBytes.
  explicit Reader(const std::string& path);
  /// The same on a stream; `name` stands for the file in messages.
  Reader(std::istream& in, std::string name);
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  const std::string& path() const { return path_; }
  const std::vector<std::string>& columns() const { return columns_; }
  /// True when the file started with a UTF-8 byte order mark (skipped).
  bool had_bom() const { return bom_; }

  /// The next whole row, nullptr at the end of the file. The row is valid until the next
  /// call. @throws teleop::InputError on a malformed line, a line longer than kMaxLineBytes
  /// ("PATH:LINE: line longer than 1048576 bytes ...", read no further than that) or a field
  /// count that differs from the header's.
  const Row* next();
  /// After next() returned nullptr: the number of the last line when the file ended inside
  /// it (that line was not read), 0 when the file ended at a line break.
  std::size_t cut_line() const { return cut_line_; }
  /// "PATH:LINE: the file ends inside this line (...); read up to line N", or empty.
  std::string cut_message() const;

  /// Checks the header: `expected` names the first columns; with `exact`, there are no
  /// others. @throws teleop::InputError "PATH:1: ..." naming the first difference (a column
  /// count, or a column's name and what it should be).
  void expect_columns(const std::vector<std::string>& expected, bool exact) const;
  /// Checks columns `first`.. are named PREFIX0, PREFIX1, ... (v0, v1, ...).
  void expect_numbered(std::size_t first, std::string_view prefix) const;

 private:
  /// How read_line() found its line.
  enum class LineEnd { kNone, kBreak, kEndOfFile };
  void read_header();
  /// Reads line `number` into line_text_ without its line break ("\n", "\r\n"): kBreak when
  /// it ended with one, kEndOfFile when the file ended inside it, kNone when the file had
  /// ended before it. @throws teleop::InputError once it is longer than kMaxLineBytes, having
  /// read at most a few kB more; teleop::Error on a read error.
  LineEnd read_line(std::size_t number);

  std::ifstream file_;
  std::istream* in_ = nullptr;
  std::string path_;
  std::vector<std::string> columns_;
  std::string line_text_;
  Row row_;
  std::size_t line_no_ = 0;
  std::size_t cut_line_ = 0;
  bool bom_ = false;
};

/// A value as messages quote it: at most 40 characters, "..." after a longer one.
std::string quote_value(std::string_view value);

}  // namespace teleop::csv
