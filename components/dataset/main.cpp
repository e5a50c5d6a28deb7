// teleop-dataset: paper 2's labelled data sets (docs/dataset.md).
//
//   teleop-dataset simulate --out DIR --operator-seed N [--hand-length CM --hand-width CM]
//       a SIMULATED operator (teleop::synthetic) plays the collection protocol and the data
//       set is written as a lab's collector writes one (operator synthetic-N);
//   teleop-dataset inspect DIR...
//       reads and checks each data set as teleop-train and teleop-eval do, and prints its
//       operator, hand size and label counts;
//   teleop-dataset recover DIR
//       finishes a data set whose collector was killed (what reached the disk is kept).

#include <cstdio>
#include <string>
#include <vector>

#include "teleop/app/app.hpp"
#include "teleop/core/error.hpp"
#include "teleop/core/log.hpp"
#include "teleop/core/time.hpp"
#include "teleop/dataset/dataset.hpp"
#include "teleop/dataset/simulated.hpp"

namespace teleop::dataset_tool {
namespace {

struct SimulateOptions {
  std::string out;
  int seed = 1;
  double hand_length_cm = synthetic::kExpertHand.length_cm;
  double hand_width_cm = synthetic::kExpertHand.width_cm;
  double style_rad = 0.05;
  dataset::SimulatedProtocol protocol;
};

int simulate(const SimulateOptions& o) {
  if (o.protocol.classifier_samples < 2 * o.protocol.classifier_repetitions) {
    log::error("--classifier-samples: got ", o.protocol.classifier_samples,
               ", expected at least 2 per motion (2 x --classifier-repetitions = ",
               2 * o.protocol.classifier_repetitions, ")");
    return app::kExitConfigError;
  }
  synthetic::GestureOperatorConfig op;
  op.seed = static_cast<std::uint64_t>(o.seed);
  op.hand = {o.hand_length_cm, o.hand_width_cm};
  op.style_rad = o.style_rad;
  const dataset::Dataset d = dataset::simulate_dataset(op, o.protocol, realtime_ns());
  dataset::write_dataset(o.out, d, d.info.operator_name + "@simulated");
  const dataset::Counts c = dataset::count(d.labels);
  log::info("wrote ", o.out, ": operator ", d.info.operator_name, " (SIMULATED, hand ",
            o.hand_length_cm, " x ", o.hand_width_cm, " cm), ", d.glove.size(),
            " glove samples; labels: ", c.classifier, " classifier, ", c.progress, " progress, ",
            c.direct, " direct");
  return app::kExitOk;
}

std::string size_text(const std::optional<double>& v) {
  if (!v) return "-";
  char b[32];
  std::snprintf(b, sizeof b, "%.1f", *v);
  return b;
}

int recover(const std::string& dir) {
  const dataset::Recovery r = dataset::recover_dataset(dir);
  log::info("recovered ", dir, ": ", r.glove_samples, " glove samples",
            r.cut_row ? " (the last row, cut in two, dropped)" : "", ", kept ", r.labels_kept,
            " of ", r.labels_found, " labels (",
            r.labels_found - r.labels_kept, " named samples that had not reached the disk)");
  try {
    const dataset::Dataset d = dataset::read_dataset(dir);
    log::info("checked: the data set reads back whole (", d.glove.size(), " glove samples, ",
              d.labels.size(), " labels)");
  } catch (const Error& e) {
    log::warn("the data set is finished, but teleop-train and teleop-eval will refuse it: ",
              e.what());
    return app::kExitFailure;
  }
  return app::kExitOk;
}

int inspect(const std::vector<std::string>& dirs) {
  std::vector<dataset::Dataset> sets;
  try {
    sets = dataset::read_datasets(dirs);
  } catch (const Error& e) {
    log::error("data set refused: ", e.what());
    return app::kExitConfigError;
  }
  std::printf("%-32s %-24s %6s %6s %8s %10s %8s %7s  %s\n", "data set", "operator", "length",
              "width", "samples", "classifier", "progress", "direct", "marked");
  for (const dataset::Dataset& d : sets) {
    const dataset::Counts c = dataset::count(d.labels);
    // SIMULATED when dataset.yaml's notes say so (teleop-dataset simulate, teleop-collect from a
    // scripted glove); nothing otherwise, which is not a claim that a person was recorded.
    const bool simulated = d.info.notes.rfind("SIMULATED", 0) == 0;
    std::printf("%-32s %-24s %6s %6s %8zu %10zu %8zu %7zu  %s\n", d.dir.c_str(),
                d.info.operator_name.c_str(), size_text(d.info.hand_length_cm).c_str(),
                size_text(d.info.hand_width_cm).c_str(), d.glove.size(), c.classifier, c.progress,
                c.direct, simulated ? "SIMULATED" : "");
  }
  return app::kExitOk;
}

}  // namespace
}  // namespace teleop::dataset_tool

int main(int argc, char** argv) {
  using namespace teleop;
  CLI::App cli{
      "teleop-dataset: paper 2's labelled data sets (docs/dataset.md): write a "
      "SIMULATED one, or check and summarise data sets"};
  app::CommonOptions common;
  app::add_common_options(cli, common);
  cli.require_subcommand(1);

  dataset_tool::SimulateOptions s;
  CLI::App* sim = cli.add_subcommand(
      "simulate", "a SIMULATED operator plays the collection protocol; writes a data set");
  sim->add_option("--out", s.out, "the data set folder (new, or empty)")->required();
  sim->add_option("--operator-seed", s.seed, "the operator's seed; the operator is synthetic-N")
      ->capture_default_str()
      ->check(CLI::Range(0, 1 << 30));
  sim->add_option("--hand-length", s.hand_length_cm, "hand length, cm")
      ->capture_default_str()
      ->check(CLI::Range(10.0, 30.0));
  sim->add_option("--hand-width", s.hand_width_cm, "hand width, cm")
      ->capture_default_str()
      ->check(CLI::Range(5.0, 20.0));
  sim->add_option("--style", s.style_rad,
                  "the operator's own offset of each closed pose (std. dev., rad)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 0.5));
  auto& p = s.protocol;
  sim->add_option("--classifier-repetitions", p.classifier_repetitions, "motions per gesture")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  sim->add_option("--classifier-samples", p.classifier_samples,
                  "glove samples per gesture over its motions (at least 2 per motion)")
      ->capture_default_str()
      ->check(CLI::Range(2, 1000000));
  sim->add_option("--progress-repetitions", p.progress_repetitions, "holds per gesture and level")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  sim->add_option("--direct-pairs", p.direct_pairs, "direct labels")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  sim->add_option("--hold-samples", p.hold_samples, "glove samples per hold and per direct pair")
      ->capture_default_str()
      ->check(CLI::Range(1, 10000));
  sim->add_option("--rate", p.rate_hz, "glove rate, Hz")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 10000.0));

  std::vector<std::string> dirs;
  CLI::App* ins = cli.add_subcommand("inspect", "check data sets and print what they hold");
  ins->add_option("DIR", dirs, "data set folders")->required();

  std::string recover_dir;
  CLI::App* rec = cli.add_subcommand(
      "recover",
      "finish a data set whose collector was killed (dataset.yaml says collecting): keep the "
      "glove rows and the labels that reached the disk");
  rec->add_option("DIR", recover_dir, "the data set folder")->required();

  return app::run(cli, argc, argv, "dataset", common, app::kExitFailure, [&] {
    if (sim->parsed()) return dataset_tool::simulate(s);
    if (rec->parsed()) return dataset_tool::recover(recover_dir);
    return dataset_tool::inspect(dirs);
  });
}
