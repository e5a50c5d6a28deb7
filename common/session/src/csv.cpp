#include "teleop/session/csv.hpp"

#include <charconv>
#include <fstream>
#include <iterator>
#include <sstream>

#include "teleop/core/error.hpp"
#include "teleop/core/format.hpp"

namespace teleop::session {
namespace {

template <typename T>
void append_chars(std::string& line, T v) {
  char buffer[32];
  const auto res = std::to_chars(buffer, buffer + sizeof buffer, v);
  line.append(buffer, res.ptr);
}

template <typename T>
bool parse_whole(std::string_view field, T& out) {
  if (field.empty()) return false;
  const auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), out);
  return ec == std::errc() && end == field.data() + field.size();
}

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

std::optional<std::vector<std::string>> split_csv(std::string_view line, std::string& error) {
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

bool parse_field(std::string_view field, double& out) { return parse_whole(field, out); }
bool parse_field(std::string_view field, std::int64_t& out) { return parse_whole(field, out); }
bool parse_field(std::string_view field, std::uint64_t& out) { return parse_whole(field, out); }
bool parse_field(std::string_view field, int& out) { return parse_whole(field, out); }

CsvTable read_csv(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open the file");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw Error(path + ": reading the file failed");
  CsvTable table;
  table.path = path;
  std::size_t pos = 0;
  std::size_t line_no = 0;
  std::string error;
  while (pos < text.size()) {
    ++line_no;
    const std::size_t nl = text.find('\n', pos);
    if (nl == std::string::npos) {  // the last line has no line break: cut off mid-write
      table.truncated_line = line_no;
      break;
    }
    std::string_view line(text.data() + pos, nl - pos);
    pos = nl + 1;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line.empty()) {
      if (line_no == 1) throw InputError(path, 1, "empty first line, expected the header");
      continue;
    }
    auto fields = split_csv(line, error);
    if (!fields) throw InputError(path, line_no, error);
    if (line_no == 1) {
      table.columns = std::move(*fields);
      continue;
    }
    if (fields->size() != table.columns.size()) {
      throw InputError(path, line_no,
                       "expected " + std::to_string(table.columns.size()) +
                           " fields as the header has, got " + std::to_string(fields->size()));
    }
    table.rows.push_back(std::move(*fields));
    table.lines.push_back(line_no);
  }
  if (table.columns.empty()) {
    throw InputError(path, 1, table.truncated_line ? "the header line is incomplete"
                                                   : "empty file, expected a header line");
  }
  return table;
}

}  // namespace teleop::session
