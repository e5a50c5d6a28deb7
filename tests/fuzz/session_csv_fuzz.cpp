// Fuzzes the CSV reader (teleop::csv::Reader) and the session readers (teleop::session:
// read_glove, read_wrist) on one arbitrary topic file, and the CSV field codec (split_line,
// append_text) on its lines.
//
// Invariants: only teleop::Error (InputError naming the file and a line) leaves a reader;
// every row the reader returns has the header's width and a line number after the previous
// one; a cut last line comes after every row read; glove rows carry one value per v column,
// wrist rows a finite position, a quaternion of norm 1 within 1e-3 (csv::Row::pose, the
// tracker's wrist CSV check) and a 0/1 dead-man; and a line split into fields, written back
// with append_text and split again gives the same fields.

#include <cmath>
#include <string>
#include <string_view>
#include <vector>

#include "fuzz_support.hpp"
#include "teleop/core/error.hpp"
#include "teleop/csv/csv.hpp"
#include "teleop/session/session.hpp"

namespace {

template <typename F>
void expect_input_errors_only(const std::string& path, F&& read) {
  try {
    read();
  } catch (const teleop::InputError& e) {
    FUZZ_CHECK(e.file() == path);
    FUZZ_CHECK(e.line() >= 1);
  } catch (const teleop::Error& e) {
    FUZZ_CHECK(std::string(e.what()).find(path) != std::string::npos);
  } catch (const std::exception& e) {
    teleop::fuzz::unexpected(e, "non-teleop exception");
  }
}

void check_field_round_trip(std::string_view line) {
  std::string error;
  const auto fields = teleop::csv::split_line(line, error);
  if (!fields) {
    FUZZ_CHECK(!error.empty());
    return;
  }
  FUZZ_CHECK(!fields->empty());
  std::string written;
  bool control = false;
  for (std::size_t i = 0; i < fields->size(); ++i) {
    if (i) written.push_back(',');
    teleop::csv::append_text(written, (*fields)[i]);
    for (const char c : (*fields)[i]) control = control || static_cast<unsigned char>(c) < 0x20;
  }
  const auto again = teleop::csv::split_line(written, error);
  FUZZ_CHECK(again.has_value());
  FUZZ_CHECK(again->size() == fields->size());
  // append_text turns control characters into spaces (one record, one line); all else is kept.
  if (!control) FUZZ_CHECK(*again == *fields);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text = teleop::fuzz::text_of(data, size);
  const std::string path = (teleop::fuzz::scratch_dir() / "topic.csv").string();
  teleop::fuzz::write_file(path, text);

  std::vector<std::size_t> row_lines;  // the lines of the rows the reader returned
  std::size_t columns = 0;
  bool table_whole = false;
  expect_input_errors_only(path, [&] {
    teleop::csv::Reader reader(path);
    columns = reader.columns().size();
    FUZZ_CHECK(columns > 0);
    std::size_t previous = 1;
    while (const teleop::csv::Row* row = reader.next()) {
      FUZZ_CHECK(row->size() == columns);
      FUZZ_CHECK(row->line() > previous);
      previous = row->line();
      row_lines.push_back(row->line());
    }
    FUZZ_CHECK(reader.cut_line() == 0 || reader.cut_line() > previous);
    table_whole = true;
  });
  expect_input_errors_only(path, [&] {
    const auto gloves = teleop::session::read_glove(path);
    // An accepted glove file is an accepted CSV table, row for row.
    FUZZ_CHECK(table_whole);
    FUZZ_CHECK(gloves.size() == row_lines.size());
    for (std::size_t i = 0; i < gloves.size(); ++i) {
      FUZZ_CHECK(gloves[i].values.size() == columns - 7);
      FUZZ_CHECK(gloves[i].header.line == row_lines[i]);
    }
  });
  expect_input_errors_only(path, [&] {
    for (const auto& w : teleop::session::read_wrist(path)) {
      FUZZ_CHECK(w.header.line >= 2);
      for (const double p : w.position) FUZZ_CHECK(std::isfinite(p));
      for (const double q : w.orientation) FUZZ_CHECK(std::isfinite(q));
      const auto& q = w.orientation;
      const double norm = std::hypot(std::hypot(q[0], q[1]), std::hypot(q[2], q[3]));
      FUZZ_CHECK(std::abs(norm - 1.0) <= teleop::csv::kUnitQuaternionTolerance);
      (void)w.deadman;
    }
  });

  std::size_t start = 0;
  while (start < text.size()) {
    const std::size_t nl = text.find('\n', start);
    const std::size_t end = nl == std::string_view::npos ? text.size() : nl;
    check_field_round_trip(text.substr(start, end - start));
    start = end + 1;
  }
  return 0;
}
