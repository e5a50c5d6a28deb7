// Fuzzes a whole session folder: the manifest and the topic files, as teleop-record
// --inspect (teleop::session::inspect), teleop-glove --source replay (read_glove) and
// teleop-tracker --replay (read_wrist) read it.
//
// The input is the manifest, then optionally the files glove.csv, wrist.csv,
// hand_command.csv, arm_command.csv, hand_state.csv and arm_state.csv in that order, each
// after a line "%%" (fewer parts: fewer files; an empty part: an empty file).
//
// Invariants: only teleop::Error leaves a reader, naming a file of the session; an accepted
// session reports each present file once, with as many samples as its rows, lost samples only
// where there are gaps, and first/last receive times of its first and last row; when both
// inspect and read_glove accept a session they agree on the number of glove samples.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "fuzz_support.hpp"
#include "teleop/core/error.hpp"
#include "teleop/session/session.hpp"

namespace {

namespace ts = teleop::session;

template <typename F>
bool expect_errors_only(const std::string& dir, F&& read) {
  try {
    read();
    return true;
  } catch (const teleop::Error& e) {
    FUZZ_CHECK(std::string(e.what()).find(dir) != std::string::npos);
  } catch (const std::exception& e) {
    teleop::fuzz::unexpected(e, "non-teleop exception");
  }
  return false;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto parts = teleop::fuzz::split_parts(teleop::fuzz::text_of(data, size), "%%");
  const std::filesystem::path dir = teleop::fuzz::scratch_dir() / "session";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  teleop::fuzz::write_file(dir / "manifest.yaml", parts[0]);
  std::size_t files = 0;
  for (std::size_t i = 1; i < parts.size() && i <= ts::kTopicCount; ++i) {
    teleop::fuzz::write_file(dir / ts::kTopics[i - 1].file, parts[i]);
    ++files;
  }
  const std::string d = dir.string();

  std::optional<ts::SessionReport> report;
  expect_errors_only(d, [&] { report = ts::inspect(d); });
  if (report) {
    FUZZ_CHECK(report->topics.size() == files);
    FUZZ_CHECK(!report->status.empty());
    for (const auto& t : report->topics) {
      FUZZ_CHECK(t.lost == 0 || t.gaps > 0);
      FUZZ_CHECK(t.gaps <= t.samples);
      if (t.samples == 0) FUZZ_CHECK(t.first_recv_ns == 0 && t.last_recv_ns == 0);
    }
  }
  std::optional<std::vector<ts::RecordedGlove>> gloves;
  expect_errors_only(d, [&] { gloves = ts::read_glove(d); });
  if (report && gloves) {
    FUZZ_CHECK(!report->topics.empty() && report->topics[0].id == ts::TopicId::kGlove);
    FUZZ_CHECK(report->topics[0].samples == gloves->size());
    if (!gloves->empty()) {
      FUZZ_CHECK(report->topics[0].first_recv_ns == gloves->front().header.recv_ns);
      FUZZ_CHECK(report->topics[0].last_recv_ns == gloves->back().header.recv_ns);
    }
  }
  expect_errors_only(d, [&] {
    for (const auto& w : ts::read_wrist(d)) FUZZ_CHECK(w.header.line >= 2);
  });
  return 0;
}
