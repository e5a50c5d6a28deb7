// Fuzzes the session CSV readers (teleop::session: read_csv, read_glove, read_wrist) on one
// arbitrary topic file, and the CSV field codec (split_csv, append_text) on its lines.
//
// Invariants: only teleop::Error (InputError naming the file and a line) leaves a reader;
// every row of an accepted table has the header's width and a line number after the header;
// glove rows carry one value per v column, wrist rows a 0/1 dead-man; and a line split into
// fields, written back with append_text and split again gives the same fields.

#include <cmath>
#include <string>
#include <string_view>
#include <vector>

#include "fuzz_support.hpp"
#include "teleop/core/error.hpp"
#include "teleop/session/csv.hpp"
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
  const auto fields = teleop::session::split_csv(line, error);
  if (!fields) {
    FUZZ_CHECK(!error.empty());
    return;
  }
  FUZZ_CHECK(!fields->empty());
  std::string written;
  bool control = false;
  for (std::size_t i = 0; i < fields->size(); ++i) {
    if (i) written.push_back(',');
    teleop::session::append_text(written, (*fields)[i]);
    for (const char c : (*fields)[i]) control = control || static_cast<unsigned char>(c) < 0x20;
  }
  const auto again = teleop::session::split_csv(written, error);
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

  expect_input_errors_only(path, [&] {
    const teleop::session::CsvTable t = teleop::session::read_csv(path);
    FUZZ_CHECK(!t.columns.empty());
    FUZZ_CHECK(t.rows.size() == t.lines.size());
    std::size_t previous = 1;
    for (std::size_t r = 0; r < t.rows.size(); ++r) {
      FUZZ_CHECK(t.rows[r].size() == t.columns.size());
      FUZZ_CHECK(t.lines[r] > previous);
      previous = t.lines[r];
    }
    FUZZ_CHECK(t.truncated_line == 0 || t.truncated_line > previous);
  });
  expect_input_errors_only(path, [&] {
    const auto gloves = teleop::session::read_glove(path);
    const auto t = teleop::session::read_csv(path);
    FUZZ_CHECK(gloves.size() == t.rows.size());
    for (std::size_t i = 0; i < gloves.size(); ++i) {
      FUZZ_CHECK(gloves[i].values.size() == t.columns.size() - 7);
      FUZZ_CHECK(gloves[i].header.line == t.lines[i]);
    }
  });
  expect_input_errors_only(path, [&] {
    for (const auto& w : teleop::session::read_wrist(path)) {
      FUZZ_CHECK(w.header.line >= 2);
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
