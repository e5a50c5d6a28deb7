// teleop-eval: paper 2's motion-mapping experiments (Section III-A), in one of two ways.
//
// On labelled data sets (--data DIR..., docs/dataset.md): leave-one-operator-out. For each
// operator, both models are trained on the other operators' data sets and evaluated on that
// operator's: classification accuracy against progress and the confusion matrix (classifier
// motions), the progress error (holds), and the gesture and direct mappings' commands against
// the held-out operator's own labelled targets (teleop/evaluation/evaluation.hpp says which).
//
// On SIMULATED testers (no --data; teleop::synthetic, the hand sizes of Tables I and II, seeds
// never used in training) with the configured models: every method against what the tester
// intended, which the generator knows (its gesture, its progress, and the SIMULATED signal
// mixer's command of the intended gesture at the intended progress), never against a
// method's own waypoints:
//   1. classification accuracy against progress, in bins of 10 %, and the confusion matrix,
//      for the five testers of Table I;
//   2. the progress error of the regressions on the same sweeps;
//   3. the gesture and direct mappings' commands against the target across the five testers
//      of Table II: over the whole sweep, at the closed grasp, and the spread of the final
//      commands across testers (the paper's Fig. 3 comparison).
//
// Tables on stdout; CSV files and a PNG plot (gnuplot) in --out-dir.

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "teleop/app/app.hpp"
#include "teleop/config/mapping_config.hpp"
#include "teleop/core/file.hpp"
#include "teleop/core/log.hpp"
#include "teleop/dataset/dataset.hpp"
#include "teleop/evaluation/evaluation.hpp"
#include "teleop/gesture/direct.hpp"
#include "teleop/gesture/gesture.hpp"
#include "teleop/synthetic/synthetic_gesture.hpp"

namespace teleop::eval {
namespace {

using evaluation::kBins;

struct Options {
  std::string out_dir;
  int seed = 7;
  int repetitions = 10;  // per tester and gesture
  int samples = 101;     // per sweep from open to closed
  bool plot = true;
  std::vector<std::string> data;  // labelled data sets: leave-one-operator-out
  learning::MlpConfig mlp;        // the direct model's training in each fold
};

std::string fmt(const char* f, double v) {
  if (std::isnan(v)) return "";
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

/// `v` right-aligned in `width` columns; "-" for NaN (nothing to count).
std::string cell(const char* f, double v, int width) {
  std::string s = std::isnan(v) ? "-" : fmt(f, v);
  if (static_cast<int>(s.size()) < width)
    s.insert(0, static_cast<std::size_t>(width) - s.size(), ' ');
  return s;
}

std::string pad(const std::string& s, std::size_t width) {
  return s.size() >= width ? s : s + std::string(width - s.size(), ' ');
}

std::string bin_label(int b) {
  return fmt("%3.0f", b * 10.0) + "-" + fmt("%3.0f", b * 10.0 + 10) + "%";
}

const std::array<std::string, 3> kGestureNames{"power", "semi-power", "precision"};

/// Writes a gnuplot script for `csv` (bins in columns 1-2, `series` series in the columns
/// after them, then "all", drawn thick) and runs it into `png`, put in place atomically.
void plot(const Options& o, const std::string& name, const std::string& title, int series) {
  const std::string csv = o.out_dir + "/" + name + ".csv";
  const std::string png = o.out_dir + "/" + name + ".png";
  const std::string script = o.out_dir + "/" + name + ".gp";
  std::string gp = "set terminal png size 800,500\nset output '" + png +
                   ".tmp'\n"
                   "set datafile separator ','\nset datafile missing ''\nset key bottom right\n"
                   "set title '" +
                   title +
                   "'\n"
                   "set xlabel 'gesture progress (%)'\nset ylabel 'accuracy (%)'\n"
                   "set yrange [0:105]\nset xrange [0:100]\nset grid\n"
                   "plot for [c=3:" +
                   std::to_string(series + 2) + "] '" + csv +
                   "' using (($1+$2)/2):c with linespoints title columnheader(c), '" + csv +
                   "' using (($1+$2)/2):" + std::to_string(series + 3) +
                   " with linespoints lw 3 title 'all'\n";
  write_file_atomic(script, gp);
  const std::string cmd = "gnuplot '" + script + "' 2>&1";
  if (std::system(cmd.c_str()) != 0) {
    std::remove((png + ".tmp").c_str());
    throw Error("gnuplot failed on " + script + " (is gnuplot-nox installed? deploy/setup.sh)");
  }
  replace_file_atomic(png + ".tmp", png);
}

/// The accuracy table and CSV: one column per series, then all.
void accuracy_table(const Options& o, const std::string& title, const std::string& csv_name,
                    const std::vector<std::string>& headers,
                    const std::vector<std::string>& csv_headers,
                    const std::vector<evaluation::ProgressBins>& bins) {
  std::string csv = "progress_bin_lo,progress_bin_hi";
  std::string table = title + "\n  progress ";
  std::size_t width = 8;
  for (const std::string& h : headers) width = std::max(width, h.size() + 2);
  for (std::size_t i = 0; i < headers.size(); ++i) {
    csv += "," + csv_headers[i];
    table += std::string(width - headers[i].size(), ' ') + headers[i];
  }
  csv += "\n";
  table += "\n";
  for (int b = 0; b < kBins; ++b) {
    csv += std::to_string(b * 10) + "," + std::to_string(b * 10 + 10);
    table += "  " + bin_label(b);
    for (const auto& s : bins) {
      const double acc = s.percent(b);
      csv += "," + fmt("%.2f", acc);
      table += cell("%.1f", acc, static_cast<int>(width));
    }
    csv += "\n";
    table += "\n";
  }
  std::printf("%s\n", table.c_str());
  write_file_atomic(o.out_dir + "/" + csv_name, csv);
}

/// `rows` names the truth: "performed" (a SIMULATED tester) or "labelled" (a data set).
std::string confusion_table(const evaluation::ConfusionMatrix& c, const std::string& rows) {
  const auto right = [](const std::string& s) { return std::string(12 - s.size(), ' ') + s; };
  std::string t = "  " + pad(rows + " \\ classified", 24);
  for (const std::string& n : kGestureNames) t += right(n);
  t += "\n";
  for (std::size_t i = 0; i < 3; ++i) {
    t += "  " + pad(kGestureNames[i], 24);
    for (std::size_t j = 0; j < 3; ++j) t += right(std::to_string(c.counts[i][j]));
    t += "\n";
  }
  t += "  accuracy " + fmt("%.1f", c.accuracy_percent()) + " % of " + std::to_string(c.total()) +
       " samples\n";
  return t;
}

std::string confusion_csv_rows(const std::string& who, const evaluation::ConfusionMatrix& c) {
  std::string s;
  for (std::size_t i = 0; i < 3; ++i) {
    s += who + "," + kGestureNames[i];
    for (std::size_t j = 0; j < 3; ++j) s += "," + std::to_string(c.counts[i][j]);
    s += "\n";
  }
  return s;
}

// ---- Leave one operator out on labelled data sets ----

int run_data(const Options& o, const config::LearnedMappingConfig& learned) {
  std::vector<dataset::Dataset> sets;
  try {
    for (const std::string& dir : o.data) {
      sets.push_back(dataset::read_dataset(dir));
      const dataset::Counts c = dataset::count(sets.back().labels);
      log::info("data set ", dir, ": operator ", sets.back().info.operator_name,
                "; labels: ", c.classifier, " classifier, ", c.progress, " progress, ", c.direct,
                " direct");
    }
  } catch (const Error& e) {
    log::error("data set refused: ", e.what());
    return app::kExitConfigError;
  }
  try {
    (void)evaluation::leave_one_operator_out(evaluation::operators_of(sets));
  } catch (const Error& e) {
    log::error(e.what(), " (dataset.yaml's operator names them)");
    return app::kExitConfigError;
  }
  std::filesystem::create_directories(o.out_dir);
  const auto trainer = [&](const evaluation::Fold& fold, const dataset::TrainingSet& set) {
    log::info("fold '", fold.held_out, "': training on ", fold.train.size(), " data sets (",
              set.classifier_x.size(), " classifier samples, ", set.progress_x.size(), " holds, ",
              set.direct_x.size(), " direct pairs), evaluating on ", fold.test.size(), " ...");
    evaluation::Models m;
    m.gesture = evaluation::train_gesture(set);
    m.direct = evaluation::train_direct(set, learned.groups, o.mlp);
    return m;
  };
  const std::vector<evaluation::OperatorResult> results =
      evaluation::leave_one_operator_out_evaluation(sets, trainer, learned.waypoints,
                                                    learned.groups);
  evaluation::OperatorResult all;
  all.operator_name = "all";
  for (const auto& r : results) {
    all.confusion += r.confusion;
    all.accuracy += r.accuracy;
    for (std::size_t g = 0; g < 3; ++g) all.progress_error[g] += r.progress_error[g];
    for (std::size_t l = 0; l < 6; ++l)
      all.progress_error_by_level[l] += r.progress_error_by_level[l];
    all.holds_gesture += r.holds_gesture;
    all.holds_direct += r.holds_direct;
    all.pairs_gesture += r.pairs_gesture;
    all.pairs_direct += r.pairs_direct;
  }
  std::vector<const evaluation::OperatorResult*> cols;
  for (const auto& r : results) cols.push_back(&r);
  cols.push_back(&all);
  std::size_t width = 8;
  for (const auto* r : cols) width = std::max(width, r->operator_name.size() + 2);
  const auto w = static_cast<int>(width);
  std::string head;
  for (const auto* r : cols)
    head += std::string(width - r->operator_name.size(), ' ') + r->operator_name;

  std::printf(
      "Leave-one-operator-out on %zu operators, %zu data sets: each column's models were "
      "trained on the other operators' data sets only\n\n",
      results.size(), sets.size());
  std::vector<std::string> names, csv_names;
  std::vector<evaluation::ProgressBins> bins;
  for (const auto* r : cols) {
    names.push_back(r->operator_name);
    csv_names.push_back(r->operator_name);
    bins.push_back(r->accuracy);
  }
  accuracy_table(o,
                 "Classification accuracy (%) against progress, held-out operators (classifier "
                 "motions; progress = position in the motion, by seq)",
                 "looo_accuracy.csv", names, csv_names, bins);

  std::printf(
      "Confusion matrix, all held-out operators (glove samples of the classifier motions)\n%s\n",
      confusion_table(all.confusion, "labelled").c_str());
  std::string conf_csv = "operator,labelled,power,semi-power,precision\n";
  for (const auto* r : cols) conf_csv += confusion_csv_rows(r->operator_name, r->confusion);
  write_file_atomic(o.out_dir + "/looo_confusion.csv", conf_csv);

  std::string prog =
      "Progress error |p - level| on the held-out holds (the labelled gesture's "
      "regression, every glove sample of a hold)\n  " +
      pad("", 12) + head + "\n";
  std::string prog_csv = "operator,gesture,level,mean_abs_error,samples\n";
  for (std::size_t g = 0; g < 3; ++g) {
    prog += "  " + pad(kGestureNames[g], 12);
    for (const auto* r : cols) {
      prog += cell("%.3f", r->progress_error[g].value(), w);
      prog_csv += r->operator_name + "," + kGestureNames[g] + ",all," +
                  fmt("%.6f", r->progress_error[g].value()) + "," +
                  std::to_string(r->progress_error[g].n) + "\n";
    }
    prog += "\n";
  }
  for (std::size_t l = 0; l < 6; ++l) {
    prog += "  " + pad("level " + fmt("%.1f", dataset::kLevels[l]), 12);
    for (const auto* r : cols) {
      prog += cell("%.3f", r->progress_error_by_level[l].value(), w);
      prog_csv += r->operator_name + ",all," + fmt("%.1f", dataset::kLevels[l]) + "," +
                  fmt("%.6f", r->progress_error_by_level[l].value()) + "," +
                  std::to_string(r->progress_error_by_level[l].n) + "\n";
    }
    prog += "\n";
  }
  std::printf("%s\n", prog.c_str());
  write_file_atomic(o.out_dir + "/looo_progress_error.csv", prog_csv);

  std::string cmd =
      "Robot commands against the held-out operator's labelled targets: RMS error, motor units "
      "0..1\n  (holds: the designed command, the waypoints played at the labelled gesture and "
      "level; direct pairs: the labelled motor setting m)\n  " +
      pad("target", 14) + pad("method", 9) + head + "\n";
  std::string cmd_csv = "operator,target,method,error_rms,samples\n";
  struct Row {
    const char* target;
    const char* method;
    evaluation::Mean evaluation::OperatorResult::*field;
  };
  const Row rows[] = {{"holds", "gesture", &evaluation::OperatorResult::holds_gesture},
                      {"holds", "direct", &evaluation::OperatorResult::holds_direct},
                      {"direct pairs", "gesture", &evaluation::OperatorResult::pairs_gesture},
                      {"direct pairs", "direct", &evaluation::OperatorResult::pairs_direct}};
  for (const Row& row : rows) {
    cmd += "  " + pad(row.target, 14) + pad(row.method, 9);
    for (const auto* r : cols) {
      const evaluation::Mean& m = r->*row.field;
      cmd += cell("%.3f", m.value(), w);
      cmd_csv += r->operator_name + "," + row.target + "," + row.method + "," +
                 fmt("%.6f", m.value()) + "," + std::to_string(m.n) + "\n";
    }
    cmd += "\n";
  }
  std::printf("%s\n", cmd.c_str());
  write_file_atomic(o.out_dir + "/looo_commands.csv", cmd_csv);
  if (o.plot) {
    plot(o, "looo_accuracy", "Classification accuracy against progress (held-out operators)",
         static_cast<int>(results.size()));
  }
  log::info(
      "wrote looo_accuracy.csv, looo_confusion.csv, looo_progress_error.csv, "
      "looo_commands.csv",
      o.plot ? ", looo_accuracy.png" : "", " in ", o.out_dir);
  return app::kExitOk;
}

// ---- SIMULATED testers ----

/// A tester of seed evaluation::tester_seed: never a training operator's.
synthetic::GestureOperator tester(const Options& o, int experiment, std::size_t i,
                                  const synthetic::HandSize& hand) {
  synthetic::GestureOperatorConfig c;
  c.seed = evaluation::tester_seed(o.seed, experiment, i);
  c.hand = hand;
  return synthetic::GestureOperator(c);
}

std::string tester_header(std::size_t t, const synthetic::HandSize& h) {
  return "T" + std::to_string(t + 1) + " " + fmt("%.1f", h.length_cm) + "x" +
         fmt("%.1f", h.width_cm);
}

/// Experiments 1 and 2 on the testers of Table I: accuracy, confusion and progress error.
void classification(const Options& o, const gesture::GestureMapping& mapping) {
  const std::size_t testers = synthetic::kClassificationTesters.size();
  std::vector<evaluation::ProgressBins> bins(testers + 1);
  std::vector<evaluation::ConfusionMatrix> confusion(testers + 1);
  std::vector<std::array<evaluation::Mean, 3>> progress(testers + 1);
  for (std::size_t t = 0; t < testers; ++t) {
    auto op = tester(o, 1, t, synthetic::kClassificationTesters[t]);
    for (int g = 1; g <= synthetic::kGestureCount; ++g) {
      for (int r = 0; r < o.repetitions; ++r) {
        op.start_repetition();
        for (int k = 0; k < o.samples; ++k) {
          const double p = static_cast<double>(k) / (o.samples - 1);
          const auto x = op.sample(g, p);
          const int predicted = static_cast<int>(mapping.classify(x));
          const double e = std::abs(mapping.progress(static_cast<gesture::Gesture>(g), x) - p);
          for (const std::size_t col : {t, testers}) {
            bins[col].add(p, predicted == g);
            confusion[col].add(g, predicted);
            progress[col][static_cast<std::size_t>(g - 1)].add(e);
          }
        }
      }
    }
  }
  std::vector<std::string> headers, csv_headers;
  for (std::size_t t = 0; t < testers; ++t) {
    headers.push_back(tester_header(t, synthetic::kClassificationTesters[t]));
    csv_headers.push_back("tester" + std::to_string(t + 1));
  }
  headers.push_back("all");
  csv_headers.push_back("all");
  accuracy_table(o,
                 "Classification accuracy (%) against progress, testers of Table I "
                 "(SIMULATED; length x width in cm; truth: the gesture the tester performed)",
                 "classification_accuracy.csv", headers, csv_headers, bins);
  std::printf("Confusion matrix, all testers of Table I (SIMULATED; samples)\n%s\n",
              confusion_table(confusion[testers], "performed").c_str());
  std::string conf_csv = "tester,performed,power,semi-power,precision\n";
  for (std::size_t t = 0; t <= testers; ++t) {
    conf_csv += confusion_csv_rows(t == testers ? "all" : std::to_string(t + 1), confusion[t]);
  }
  write_file_atomic(o.out_dir + "/confusion.csv", conf_csv);

  std::string table =
      "Progress error |p - p_true| (the performed gesture's regression, every sample of the "
      "sweeps), testers of Table I (SIMULATED)\n  " +
      pad("gesture", 12);
  for (const auto& h : headers) table += std::string(14 - h.size(), ' ') + h;
  table += "\n";
  std::string csv = "gesture,tester,mean_abs_error\n";
  for (std::size_t g = 0; g < 3; ++g) {
    table += "  " + pad(kGestureNames[g], 12);
    for (std::size_t t = 0; t <= testers; ++t) {
      table += cell("%.3f", progress[t][g].value(), 14);
      csv += kGestureNames[g] + "," + (t == testers ? "all" : std::to_string(t + 1)) + "," +
             fmt("%.6f", progress[t][g].value()) + "\n";
    }
    table += "\n";
  }
  std::printf("%s\n", table.c_str());
  write_file_atomic(o.out_dir + "/progress_error.csv", csv);
}

/// Experiment 3 on the testers of Table II: every tester sweeps each gesture from open to
/// closed; both mappings' commands against the target (evaluation::synthetic_target).
void commands(const Options& o, const gesture::GestureMapping& gm,
              const gesture::DirectMapping& dm) {
  const std::size_t testers = synthetic::kMappingTesters.size();
  std::string csv =
      "gesture,method,tester,length_cm,width_cm,error_rms_sweep,error_rms_closed,"
      "final_command_mean\n";
  std::string table =
      "Robot commands against the target, testers of Table II (SIMULATED): RMS error in motor "
      "units 0..1 to the\n  SIMULATED signal mixer's command of the intended gesture at the "
      "intended progress; T1..T5 and mean over the whole sweep,\n  closed: at p = 1, spread: "
      "of the final commands across testers\n  gesture     method    ";
  for (std::size_t t = 0; t < testers; ++t) table += "     T" + std::to_string(t + 1);
  table += "    mean  closed  spread  gesture/direct\n";
  for (int g = 1; g <= synthetic::kGestureCount; ++g) {
    const auto gi = static_cast<std::size_t>(g - 1);
    double sweep_mean[2] = {0, 0};
    std::string rows[2];
    for (int method = 0; method < 2; ++method) {
      const char* method_name = method == 0 ? "gesture" : "direct";
      rows[method] = "  " + pad(kGestureNames[gi], 11) + " " + pad(method_name, 9);
      std::vector<gesture::Motors> finals(testers);
      double closed_mean = 0.0;
      for (std::size_t t = 0; t < testers; ++t) {
        auto op = tester(o, 2, t, synthetic::kMappingTesters[t]);
        evaluation::Mean sweep, closed;
        gesture::Motors sum{};
        for (int r = 0; r < o.repetitions; ++r) {
          op.start_repetition();
          for (int k = 0; k < o.samples; ++k) {
            const double p = static_cast<double>(k) / (o.samples - 1);
            const auto x = op.sample(g, p);
            const auto res = method == 0 ? gm.map(x) : dm.map(x);
            if (!res) throw Error("a synthetic sample was refused");
            const double e = evaluation::rms_error(res->motors, evaluation::synthetic_target(g, p));
            sweep.add(e);
            if (k == o.samples - 1) {
              closed.add(e);
              for (std::size_t m = 0; m < gesture::kMotors; ++m) sum[m] += res->motors[m];
            }
          }
        }
        for (double& v : sum) v /= o.repetitions;
        finals[t] = sum;
        sweep_mean[method] += sweep.value() / static_cast<double>(testers);
        closed_mean += closed.value() / static_cast<double>(testers);
        rows[method] += fmt("%7.3f", sweep.value());
        double mean_cmd = 0.0;
        for (const double v : sum) mean_cmd += v / static_cast<double>(gesture::kMotors);
        csv += kGestureNames[gi] + "," + method_name + "," + std::to_string(t + 1) + "," +
               fmt("%.1f", synthetic::kMappingTesters[t].length_cm) + "," +
               fmt("%.1f", synthetic::kMappingTesters[t].width_cm) + "," +
               fmt("%.6f", sweep.value()) + "," + fmt("%.6f", closed.value()) + "," +
               fmt("%.6f", mean_cmd) + "\n";
      }
      // Spread: per motor, the standard deviation of the testers' final commands; mean over motors.
      double spread_all = 0.0;
      for (std::size_t m = 0; m < gesture::kMotors; ++m) {
        double mu = 0.0, var = 0.0;
        for (const auto& f : finals) mu += f[m] / static_cast<double>(testers);
        for (const auto& f : finals)
          var += (f[m] - mu) * (f[m] - mu) / static_cast<double>(testers);
        spread_all += std::sqrt(var) / static_cast<double>(gesture::kMotors);
      }
      rows[method] +=
          fmt("%8.3f", sweep_mean[method]) + fmt("%8.3f", closed_mean) + fmt("%8.3f", spread_all);
      csv +=
          kGestureNames[gi] + "," + method_name + ",spread,,,,," + fmt("%.6f", spread_all) + "\n";
    }
    rows[0] += fmt("%12.1f %%", 100.0 * sweep_mean[0] / sweep_mean[1]);
    table += rows[0] + "\n" + rows[1] + "\n";
  }
  std::printf("%s\n", table.c_str());
  write_file_atomic(o.out_dir + "/command_error.csv", csv);
}

}  // namespace
}  // namespace teleop::eval

int main(int argc, char** argv) {
  using namespace teleop;
  CLI::App cli{
      "teleop-eval: paper 2's motion-mapping experiments, leave-one-operator-out on labelled "
      "data sets (--data, docs/dataset.md) or on SIMULATED testers against what they intended "
      "(classification accuracy against progress, confusion, progress error, gesture vs direct "
      "commands)"};
  app::CommonOptions common;
  app::add_common_options(cli, common);
  eval::Options o;
  cli.add_option("--out-dir", o.out_dir, "where the CSV files and the PNG plot go")->required();
  CLI::Option* data =
      cli.add_option("--data", o.data,
                     "labelled data sets of at least 2 operators: leave-one-operator-out "
                     "(models trained per fold; the configured models are not used)");
  cli.add_option("--seed", o.seed, "seed of the synthetic testers")
      ->capture_default_str()
      ->check(CLI::Range(0, 1 << 20))
      ->excludes(data);
  cli.add_option("--repetitions", o.repetitions, "repetitions per tester and gesture (synthetic)")
      ->capture_default_str()
      ->check(CLI::Range(1, 10000))
      ->excludes(data);
  cli.add_option("--samples", o.samples, "samples per sweep from open to closed (synthetic)")
      ->capture_default_str()
      ->check(CLI::Range(10, 100000))
      ->excludes(data);
  cli.add_option("--max-epochs", o.mlp.max_epochs,
                 "with --data: the direct model's training stops here at the latest, per fold")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000000))
      ->needs(data);
  cli.add_flag("!--no-plot", o.plot, "skip the PNG plot");
  return app::run(cli, argc, argv, "eval", common, app::kExitFailure, [&]() -> int {
    const config::MappingConfig config = config::load_mapping_config(common.config);
    const auto& l = config.learned;
    if (!o.data.empty()) return eval::run_data(o, l);
    const gesture::GestureMapping gm(gesture::load_gesture_model(l.gesture_model), l.waypoints);
    const gesture::DirectMapping dm(gesture::load_direct_model(l.direct_model), l.groups,
                                    l.direct_model);
    std::filesystem::create_directories(o.out_dir);
    eval::classification(o, gm);
    eval::commands(o, gm, dm);
    if (o.plot) {
      eval::plot(o, "classification_accuracy",
                 "Classification accuracy against progress (SIMULATED testers of Table I)",
                 static_cast<int>(synthetic::kClassificationTesters.size()));
    }
    log::info(
        "wrote classification_accuracy.csv, confusion.csv, progress_error.csv, "
        "command_error.csv",
        o.plot ? ", classification_accuracy.png" : "", " in ", o.out_dir);
    return app::kExitOk;
  });
}
