#include "teleop/csv/csv.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>

#include "teleop/core/error.hpp"
#include "teleop/core/file.hpp"
#include "teleop/core/format.hpp"

namespace teleop::csv {
namespace {

template <typename T>
void append_chars(std::string& line, T v) {
  char buffer[32];
  const auto res = std::to_chars(buffer, buffer + sizeof buffer, v);
  line.append(buffer, res.ptr);
}

template <typename T>
ParseStatus parse_whole(std::string_view field, T& out) {
  if (field.empty()) return ParseStatus::kNotANumber;
  T v{};
  const auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), v);
  if (end != field.data() + field.size()) return ParseStatus::kNotANumber;
  if (ec == std::errc::result_out_of_range) return ParseStatus::kOutOfRange;
  if (ec != std::errc()) return ParseStatus::kNotANumber;
  out = v;
  return ParseStatus::kOk;
}

template <typename T>
std::string range_of() {
  return "[" + std::to_string(std::numeric_limits<T>::min()) + ", " +
         std::to_string(std::numeric_limits<T>::max()) + "]";
}

constexpr std::string_view kUtf8Bom = "\xEF\xBB\xBF";

}  // namespace

void append_text(std::string& line, std::string_view field) {
  const bool quote = field.find_first_of(",\"") != std::string_view::npos;
  if (quote) line.push_back('"');
  for (char c : field) {
    if (c == '"') line.push_back('"');
    // One sample, one line: control characters (a peer's string could hold a line break)
    // become spaces.
    line.push_back(static_cast<unsigned char>(c) < 0x20 ? ' ' : c);
  }
  if (quote) line.push_back('"');
}

void append_number(std::string& line, double v) { append_double(line, v); }
void append_number(std::string& line, std::int64_t v) { append_chars(line, v); }
void append_number(std::string& line, std::uint64_t v) { append_chars(line, v); }

std::optional<std::vector<std::string>> split_line(std::string_view line, std::string& error) {
  std::vector<std::string> fields;
  std::string field;
  std::size_t i = 0;
  while (true) {
    field.clear();
    if (i < line.size() && line[i] == '"') {
      ++i;
      while (true) {
        if (i >= line.size()) {
          error = "unterminated quoted field";
          return std::nullopt;
        }
        if (line[i] == '"') {
          if (i + 1 < line.size() && line[i + 1] == '"') {
            field.push_back('"');
            i += 2;
            continue;
          }
          ++i;
          break;
        }
        field.push_back(line[i++]);
      }
      if (i < line.size() && line[i] != ',') {
        error = "text after a closing quote";
        return std::nullopt;
      }
    } else {
      const std::size_t comma = line.find(',', i);
      const std::size_t end = comma == std::string_view::npos ? line.size() : comma;
      field.assign(line.substr(i, end - i));
      i = end;
    }
    fields.push_back(field);
    if (i >= line.size()) break;
    ++i;  // the comma
  }
  return fields;
}

ParseStatus parse_number(std::string_view field, double& out) { return parse_whole(field, out); }
ParseStatus parse_number(std::string_view field, std::int64_t& out) {
  return parse_whole(field, out);
}
ParseStatus parse_number(std::string_view field, std::uint64_t& out) {
  return parse_whole(field, out);
}
ParseStatus parse_number(std::string_view field, int& out) { return parse_whole(field, out); }

std::string quote_value(std::string_view value) {
  constexpr std::size_t kMax = 40;
  if (value.size() <= kMax) return "'" + std::string(value) + "'";
  return "'" + std::string(value.substr(0, kMax)) + "...' (" + std::to_string(value.size()) +
         " characters)";
}

// ---- Row ----

double Row::finite(std::size_t col) const {
  const double v = number<double>(col);
  if (!std::isfinite(v)) bad(col, "a finite number");
  return v;
}

void Row::bad(std::size_t col, std::string_view expected) const {
  const std::string name =
      col < reader_->columns().size() ? reader_->columns()[col] : std::to_string(col + 1);
  throw InputError(reader_->path(), line_,
                   "column '" + name + "': got " + quote_value(fields_[col]) + ", expected " +
                       std::string(expected));
}

void Row::fail(const std::string& what) const { throw InputError(reader_->path(), line_, what); }

PoseFields Row::pose(std::size_t first) const {
  PoseFields p;
  for (std::size_t i = 0; i < 3; ++i) p.position[i] = finite(first + i);
  for (std::size_t i = 0; i < 4; ++i) p.orientation[i] = finite(first + 3 + i);
  const auto& q = p.orientation;
  // hypot: no overflow to inf for finite components (1e200).
  const double norm = std::hypot(std::hypot(q[0], q[1]), std::hypot(q[2], q[3]));
  if (std::abs(norm - 1.0) > kUnitQuaternionTolerance) {
    char text[64];
    if (norm < 1e6) {
      std::snprintf(text, sizeof text, "norm %.6f", norm);
    } else {
      std::snprintf(text, sizeof text, "norm %.6g", norm);
    }
    const auto& c = reader_->columns();
    fail("the quaternion (" + c[first + 3] + "," + c[first + 4] + "," + c[first + 5] + "," +
         c[first + 6] + ") is not unit: " + text + ", expected 1 within " +
         format_double(kUnitQuaternionTolerance));
  }
  return p;
}

void Row::bad_number(std::size_t col, ParseStatus s, double) const {
  if (s != ParseStatus::kOutOfRange) bad(col, "a number");
  // std::from_chars says out of range both for a magnitude too large for a double and for one
  // too close to 0 to be told from it (1e-400); strtod, which rounds instead, tells them apart.
  const double rounded = std::strtod(fields_[col].c_str(), nullptr);
  bad(col, std::abs(rounded) > 1.0
               ? "a number within the range of a double (magnitude below 1.8e308)"
               : "a number within the range of a double (0, or a magnitude that does not "
                 "round to 0: above 2.47e-324)");
}
void Row::bad_number(std::size_t col, ParseStatus s, std::int64_t) const {
  bad(col, s == ParseStatus::kOutOfRange ? "an integer in " + range_of<std::int64_t>()
                                         : std::string("an integer"));
}
void Row::bad_number(std::size_t col, ParseStatus s, std::uint64_t) const {
  bad(col, s == ParseStatus::kOutOfRange ? "an integer in " + range_of<std::uint64_t>()
                                         : std::string("a non-negative integer"));
}
void Row::bad_number(std::size_t col, ParseStatus s, int) const {
  bad(col, s == ParseStatus::kOutOfRange ? "an integer in " + range_of<int>()
                                         : std::string("an integer"));
}

// ---- Reader ----

Reader::Reader(const std::string& path) : path_(path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);  // a symbolic link: what it points to
  if (fs::is_directory(st)) throw Error(path + ": is a folder, expected a CSV file");
  // Checked before the open: opening a FIFO blocks until a writer comes, and a device such
  // as /dev/zero or /dev/urandom never ends (the line limit below also stops that one).
  if (fs::exists(st) && !fs::is_regular_file(st)) {
    throw Error(path + ": not a regular file (a device, FIFO or socket), expected a CSV file");
  }
  file_.open(path, std::ios::binary);
  if (!file_) throw Error(path + ": cannot open the file (" + open_failure(path) + ")");
  in_ = &file_;
  row_.reader_ = this;
  read_header();
}

Reader::Reader(std::istream& in, std::string name) : in_(&in), path_(std::move(name)) {
  row_.reader_ = this;
  read_header();
}

Reader::LineEnd Reader::read_line(std::size_t number) {
  const auto too_long = [&] {
    throw InputError(path_, number,
                     "line longer than " + std::to_string(kMaxLineBytes) +
                         " bytes, the longest a CSV line may be (is this a CSV file?)");
  };
  // In chunks, checking the length after each: std::getline would read a line of any length
  // (a file of no line break, a device) into memory whole.
  line_text_.clear();
  char chunk[4096];
  LineEnd end = LineEnd::kBreak;
  while (true) {
    in_->getline(chunk, sizeof chunk);
    const auto got = static_cast<std::size_t>(in_->gcount());
    if (in_->bad()) throw Error(path_ + ": reading the file failed");
    if (in_->eof()) {  // the file ended before a line break
      line_text_.append(chunk, got);
      end = line_text_.empty() ? LineEnd::kNone : LineEnd::kEndOfFile;
      break;
    }
    if (!in_->fail()) {  // a line break: extracted and counted in gcount, not stored
      line_text_.append(chunk, got - 1);
      break;
    }
    // The chunk is full and the line goes on ("\r" of a "\r\n" may still come).
    line_text_.append(chunk, got);
    in_->clear();
    if (line_text_.size() > kMaxLineBytes + 1) too_long();
  }
  if (!line_text_.empty() && line_text_.back() == '\r') line_text_.pop_back();
  if (line_text_.size() > kMaxLineBytes) too_long();
  return end;
}

void Reader::read_header() {
  const LineEnd end = read_line(1);
  if (end == LineEnd::kNone) throw InputError(path_, 1, "empty file, expected a header line");
  line_no_ = 1;
  const bool cut = end == LineEnd::kEndOfFile;
  if (line_text_.rfind(kUtf8Bom, 0) == 0) {
    bom_ = true;
    line_text_.erase(0, kUtf8Bom.size());
  } else if (line_text_.rfind("\xFF\xFE", 0) == 0 || line_text_.rfind("\xFE\xFF", 0) == 0) {
    throw InputError(path_, 1,
                     "the file is UTF-16 (it starts with a UTF-16 byte order mark); expected "
                     "UTF-8 or ASCII text");
  }
  if (cut) throw InputError(path_, 1, "the header line is incomplete (the file ends inside it)");
  if (line_text_.empty()) throw InputError(path_, 1, "empty first line, expected the header");
  std::string error;
  auto fields = split_line(line_text_, error);
  if (!fields) throw InputError(path_, 1, error);
  columns_ = std::move(*fields);
}

const Row* Reader::next() {
  while (true) {
    const LineEnd end = read_line(line_no_ + 1);
    if (end == LineEnd::kNone) return nullptr;
    ++line_no_;
    if (end == LineEnd::kEndOfFile) {  // no line break after it: the line was cut mid-write
      cut_line_ = line_no_;
      return nullptr;
    }
    if (line_text_.empty()) continue;
    std::string error;
    auto fields = split_line(line_text_, error);
    if (!fields) throw InputError(path_, line_no_, error);
    if (fields->size() != columns_.size()) {
      throw InputError(path_, line_no_,
                       "expected " + std::to_string(columns_.size()) +
                           " fields as the header has, got " + std::to_string(fields->size()));
    }
    row_.fields_ = std::move(*fields);
    row_.line_ = line_no_;
    return &row_;
  }
}

std::string Reader::cut_message() const {
  if (cut_line_ == 0) return {};
  return path_ + ":" + std::to_string(cut_line_) +
         ": the file ends inside this line (an interrupted recording or copy); read up to "
         "line " +
         std::to_string(cut_line_ - 1);
}

void Reader::expect_columns(const std::vector<std::string>& expected, bool exact) const {
  const std::string list =
      expected.size() == 1 ? expected.front() : expected.front() + ",...," + expected.back();
  if (columns_.size() < expected.size() || (exact && columns_.size() != expected.size())) {
    throw InputError(path_, 1,
                     "expected " + std::string(exact ? "" : "at least ") +
                         std::to_string(expected.size()) + " columns (" + list + "), got " +
                         std::to_string(columns_.size()));
  }
  for (std::size_t i = 0; i < expected.size(); ++i) {
    if (columns_[i] != expected[i]) {
      throw InputError(path_, 1,
                       "column " + std::to_string(i + 1) + " should be '" + expected[i] +
                           "', got " + quote_value(columns_[i]));
    }
  }
}

void Reader::expect_numbered(std::size_t first, std::string_view prefix) const {
  for (std::size_t c = first; c < columns_.size(); ++c) {
    const std::string want = std::string(prefix) + std::to_string(c - first);
    if (columns_[c] != want) {
      throw InputError(path_, 1,
                       "column " + std::to_string(c + 1) + " should be '" + want + "', got " +
                           quote_value(columns_[c]));
    }
  }
}

}  // namespace teleop::csv
