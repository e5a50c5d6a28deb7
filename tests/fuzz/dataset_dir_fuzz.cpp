// Fuzzes a labelled data set's own files (docs/dataset.md) as teleop-train --data,
// teleop-eval --data and teleop-dataset inspect read them (teleop::dataset::read_dataset),
// over a fixed, valid glove session: a SIMULATED operator's (seed 1; 2 motions of 6 samples
// per gesture, 1 hold of 2 samples per gesture and level, 3 direct pairs), written once.
//
// The input is dataset.yaml, then labels.csv after a line "%%" (no second part: no
// labels.csv).
//
// Invariants: only teleop::Error leaves the reader, naming a file of the data set; an
// accepted data set's labels are valid (gesture 1..3 or none, a level of the six, motor values
// in [0, 1], every label covering glove samples, no two sharing one) and reduce to as many
// training samples as their kinds say.

#include <cmath>
#include <filesystem>
#include <optional>
#include <string>

#include "fuzz_support.hpp"
#include "teleop/core/error.hpp"
#include "teleop/dataset/dataset.hpp"
#include "teleop/dataset/simulated.hpp"

namespace {

namespace td = teleop::dataset;

/// The data set folder, its session written on first use.
const std::filesystem::path& dataset_dir() {
  static const std::filesystem::path dir = [] {
    const std::filesystem::path d = teleop::fuzz::scratch_dir() / "dataset";
    std::filesystem::remove_all(d);
    td::SimulatedProtocol p;
    p.classifier_repetitions = 2;
    p.classifier_samples = 12;
    p.progress_repetitions = 1;
    p.direct_pairs = 3;
    p.hold_samples = 2;
    teleop::synthetic::GestureOperatorConfig op;
    op.seed = 1;
    td::write_dataset(d.string(), td::simulate_dataset(op, p, 1'800'000'000'000'000'000LL),
                      "synthetic-1@simulated");
    return d;
  }();
  return dir;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto parts = teleop::fuzz::split_parts(teleop::fuzz::text_of(data, size), "%%");
  const std::filesystem::path& dir = dataset_dir();
  teleop::fuzz::write_file(dir / "dataset.yaml", parts[0]);
  std::filesystem::remove(dir / "labels.csv");
  if (parts.size() > 1) teleop::fuzz::write_file(dir / "labels.csv", parts[1]);
  const std::string d = dir.string();
  std::optional<td::Dataset> set;
  try {
    set = td::read_dataset(d);
  } catch (const teleop::Error& e) {
    FUZZ_CHECK(std::string(e.what()).find(d) != std::string::npos);
  } catch (const std::exception& e) {
    teleop::fuzz::unexpected(e, "non-teleop exception");
  }
  if (!set) return 0;
  FUZZ_CHECK(td::valid_operator_name(set->info.operator_name));
  std::size_t classifier_samples = 0;
  for (const td::Label& l : set->labels) {
    const auto rows = set->samples(l);
    FUZZ_CHECK(!rows.empty());
    FUZZ_CHECK(rows.front().seq == l.first_seq && rows.back().seq == l.last_seq);
    if (l.kind == td::Kind::kDirect) {
      FUZZ_CHECK(l.gesture == 0);
      for (const double m : l.motors) FUZZ_CHECK(m >= 0.0 && m <= 1.0);
    } else {
      FUZZ_CHECK(l.gesture >= 1 && l.gesture <= 3);
    }
    if (l.kind == td::Kind::kProgress) {
      bool one_of = false;
      for (const double v : td::kLevels) one_of = one_of || v == l.level;
      FUZZ_CHECK(one_of);
    }
    if (l.kind == td::Kind::kClassifier) classifier_samples += rows.size();
  }
  td::TrainingSet t;
  t.append(*set);
  const td::Counts c = td::count(set->labels);
  FUZZ_CHECK(t.classifier_x.size() == classifier_samples);
  FUZZ_CHECK(t.progress_x.size() == c.progress);
  FUZZ_CHECK(t.direct_x.size() == c.direct);
  for (const double p : t.classifier_progress) FUZZ_CHECK(p >= 0.0 && p <= 1.0);
  return 0;
}
