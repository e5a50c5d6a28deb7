// teleop-eval: paper 2's motion-mapping experiments (Section III-A), in one of two ways.
//
// On labelled data sets (--data DIR..., docs/dataset.md): leave-one-operator-out. For each
// operator, both models are trained on the other operators' data sets and evaluated on that
// operator's: classification accuracy against progress and the confusion matrix (classifier
// motions), the progress error (holds), and the gesture and direct mappings' commands against
// the held-out operator's own labelled targets (teleop/evaluation/evaluation.hpp says which);
// the epoch each network of the direct model stopped at. With --train OPERATOR, paper 2's way:
// the models trained once on that expert's data sets and evaluated on each other operator.
//
// --mlp-stop: the direct model's stop rule epoch by epoch (docs/evaluation.md). --paper1:
// paper 1's evidence by geometry (docs/evaluation.md).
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
#include <algorithm>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "teleop/app/app.hpp"
#include "teleop/config/mapping_config.hpp"
#include "teleop/core/file.hpp"
#include "teleop/core/log.hpp"
#include "teleop/dataset/dataset.hpp"
#include "teleop/evaluation/evaluation.hpp"
#include "teleop/evaluation/paper1.hpp"
#include "teleop/session/session.hpp"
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
  std::string train_operator;      // with --data: train on this operator only, evaluate the others
  bool mlp_stop = false;             // the direct model's stop rule, epoch by epoch
  bool paper1 = false;               // paper 1's evidence by geometry
  std::vector<std::string> sessions;  // recorded CyberGlove sessions for the fingertip criterion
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
    sets = dataset::read_datasets(o.data);
    for (const dataset::Dataset& d : sets) {
      const dataset::Counts c = dataset::count(d.labels);
      log::info("data set ", d.dir, ": operator ", d.info.operator_name, "; labels: ",
                c.classifier, " classifier, ", c.progress, " progress, ", c.direct, " direct");
    }
  } catch (const Error& e) {
    log::error("data set refused: ", e.what());
    return app::kExitConfigError;
  }
  const bool one = !o.train_operator.empty();
  const std::string pre = one ? "one_" : "looo_";  // the output files' prefix
  std::size_t folds = 0;
  try {
    const auto ops = evaluation::operators_of(sets);
    folds = one ? evaluation::train_on_one(ops, o.train_operator).size()
                : evaluation::leave_one_operator_out(ops).size();
  } catch (const Error& e) {
    log::error(e.what(), " (dataset.yaml's operator names them)");
    return app::kExitConfigError;
  }
  std::filesystem::create_directories(o.out_dir);
  // Per training: the fold (or the one expert) and each network's report.
  std::vector<std::pair<std::string, std::vector<learning::MlpTrainReport>>> stopped;
  const auto trainer = [&](const evaluation::Fold& fold, const dataset::TrainingSet& set) {
    log::info(one ? "operator '" + o.train_operator + "'" : "fold '" + fold.held_out + "'",
              ": training on ", fold.train.size(), " data sets (",
              set.classifier_x.size(), " classifier samples, ", set.progress_x.size(), " holds, ",
              set.direct_x.size(), " direct pairs), evaluating on ",
              one ? "each of the " + std::to_string(folds) + " other operators"
                  : std::to_string(fold.test.size()) + " data sets",
              " ...");
    evaluation::Models m;
    m.gesture = evaluation::train_gesture(set);
    std::vector<learning::MlpTrainReport> reports;
    m.direct = evaluation::train_direct(set, learned.groups, o.mlp, &reports);
    stopped.emplace_back(one ? o.train_operator : fold.held_out, std::move(reports));
    return m;
  };
  const std::vector<evaluation::OperatorResult> results =
      one ? evaluation::train_on_one_evaluation(sets, o.train_operator, trainer, learned.waypoints,
                                                learned.groups)
          : evaluation::leave_one_operator_out_evaluation(sets, trainer, learned.waypoints,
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

  std::string simulated;  // operators whose dataset.yaml says SIMULATED (a synthetic operator's)
  for (const dataset::Dataset& d : sets) {
    if (d.info.notes.rfind("SIMULATED", 0) == 0 &&
        simulated.find("'" + d.info.operator_name + "'") == std::string::npos) {
      simulated += (simulated.empty() ? "'" : ", '") + d.info.operator_name + "'";
    }
  }
  if (!simulated.empty()) {
    std::printf(
        "SIMULATED operators (their dataset.yaml notes say so): %s; what they show is the software's, not people's\n",
        simulated.c_str());
  }
  if (one) {
    std::printf(
        "Train on one expert (paper 2, Sec. II-A): the models were trained on the data sets of operator "
        "'%s' only and evaluated on each of the %zu other operators (%zu data sets in all)\n\n",
        o.train_operator.c_str(), results.size(), sets.size());
  } else {
    std::printf(
        "Leave-one-operator-out on %zu operators, %zu data sets: each column's models were "
        "trained on the other operators' data sets only\n\n",
        results.size(), sets.size());
  }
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
                 pre + "accuracy.csv", names, csv_names, bins);

  std::printf(
      "Confusion matrix, all held-out operators (glove samples of the classifier motions)\n%s\n",
      confusion_table(all.confusion, "labelled").c_str());
  std::string conf_csv = "operator,labelled,power,semi-power,precision\n";
  for (const auto* r : cols) conf_csv += confusion_csv_rows(r->operator_name, r->confusion);
  write_file_atomic(o.out_dir + "/" + pre + "confusion.csv", conf_csv);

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
  write_file_atomic(o.out_dir + "/" + pre + "progress_error.csv", prog_csv);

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
  write_file_atomic(o.out_dir + "/" + pre + "commands.csv", cmd_csv);

  // The epoch each of the direct model's networks stopped at, per training.
  std::string ep = std::string("Direct model: the epoch each network stopped (stop rule '") +
                   learning::stop_rule_name(o.mlp.stop_rule) + "', at most " +
                   std::to_string(o.mlp.max_epochs) + " epochs; * the cap, not the rule)\n  " +
                   pad(one ? "trained on" : "held out", 14);
  std::string ep_csv = "training,network,epochs,stopped_by,final_mse\n";
  const std::vector<gesture::FingerGroup>& gs = learned.groups;
  const auto right = [](const std::string& s) {
    return std::string(s.size() < 10 ? 10 - s.size() : 1, ' ') + s;
  };
  for (const auto& g : gs) ep += right(g.name);
  ep += "\n";
  for (const auto& [who, reports] : stopped) {
    ep += "  " + pad(who, 14);
    for (std::size_t n = 0; n < reports.size(); ++n) {
      ep += right(std::to_string(reports[n].epochs) + (reports[n].converged ? " " : "*"));
      ep_csv += who + "," + (n < gs.size() ? gs[n].name : std::to_string(n)) + "," +
                std::to_string(reports[n].epochs) + "," + (reports[n].converged ? "rule" : "cap") +
                "," + fmt("%.9g", reports[n].mse) + "\n";
    }
    ep += "\n";
  }
  std::printf("%s\n", ep.c_str());
  write_file_atomic(o.out_dir + "/" + pre + "stop_epochs.csv", ep_csv);
  if (o.plot) {
    plot(o, pre + "accuracy", "Classification accuracy against progress (held-out operators)",
         static_cast<int>(results.size()));
  }
  log::info("wrote ", pre, "accuracy.csv, ", pre, "confusion.csv, ", pre, "progress_error.csv, ",
            pre, "commands.csv, ", pre, "stop_epochs.csv", o.plot ? ", " + pre + "accuracy.png" : "",
            " in ", o.out_dir);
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


// ---- Paper 2, Appendix A: when does the MLP stop rule fire? ----

int run_mlp_stop(const Options& o, const config::LearnedMappingConfig& learned) {
  std::filesystem::create_directories(o.out_dir);
  const evaluation::StopRuleStudy st = evaluation::stop_rule_study(o.mlp, learned.groups, o.seed);
  learning::MlpConfig change = o.mlp, none = o.mlp;
  change.stop_rule = learning::StopRule::kChange;
  none.stop_rule = learning::StopRule::kNoImprovement;
  const auto& rc = st.change;
  const auto& rn = st.no_improvement;
  std::printf(
      "The direct model's stop rule (paper 2, Appendix A: \"the training is stopped when MSE loss changes are smaller\n"
      "than 1e-6 for 20 consecutive epochs\"; Adam, lr %g, mini-batches of %d, at most %d epochs), on teleop-train\n"
      "--seed 42's SIMULATED expert pairs (%zu). Compared: each network's own epoch MSE (standardised outputs) against\n"
      "the rule's threshold; then both rules' models against a held-out SIMULATED operator's labelled pairs (Table II\n"
      "tester 1), which neither model was trained on.\n\n"
      "Rule 'change' (the words read literally; teleop-train's): |MSE(e) - MSE(e-1)| < %g, %d epochs in a row\n"
      "  %-8s %7s %10s %11s %13s %13s %12s %12s\n",
      change.learning_rate, change.batch_size, change.max_epochs, st.pairs, change.tolerance, change.patience,
      "network", "epochs", "stopped by", "final MSE", "median|dMSE|", "min|dMSE|", "epochs<tol", "longest run");
  for (std::size_t n = 0; n < rc.size(); ++n) {
    const evaluation::LossHistoryStats h = evaluation::loss_history_stats(rc[n].epoch_mse, change.tolerance);
    std::printf("  %-8s %7d %10s %11.3g %13.3g %13.3g %12d %12d\n", st.networks[n].c_str(), rc[n].epochs,
                rc[n].converged ? "the rule" : "the cap", rc[n].mse, h.median_abs_change, h.min_abs_change,
                h.below, h.longest_run);
  }
  std::printf(
      "\n  The epoch MSE is a sum over shuffled mini-batches taken while the weights move: from one epoch to the\n"
      "  next it moves by the median above against a tolerance of %g, and %d epochs in a row below it do not\n"
      "  occur (longest run above); the rule can only fire once Adam's steps stop moving the loss, which at lr\n"
      "  %g on mini-batches they do not (mlp_epoch_mse.csv, mlp_epoch_mse.png).\n\n"
      "Rule 'no-improvement' (chosen; scikit-learn's reading of tol / n_iter_no_change): an epoch counts when its MSE\n"
      "  is not below the lowest before it by %g (a rise counts), %d epochs in a row stop\n"
      "  %-8s %7s %10s %11s %11s\n",
      change.tolerance, change.patience, change.learning_rate, none.tolerance, none.patience, "network", "epochs",
      "stopped by", "final MSE", "best MSE");
  for (std::size_t n = 0; n < rn.size(); ++n) {
    const auto& h = rn[n].epoch_mse;
    std::printf("  %-8s %7d %10s %11.3g %11.3g\n", st.networks[n].c_str(), rn[n].epochs,
                rn[n].converged ? "the rule" : "the cap", rn[n].mse,
                h.empty() ? 0.0 : *std::min_element(h.begin(), h.end()));
  }
  std::printf(
      "\n  Held-out SIMULATED operator, RMS motor error (0..1): rule 'change' (%s) %.4f, rule 'no-improvement' %.4f\n"
      "  teleop-train keeps rule 'change' (the shipped model files, byte for byte); teleop-eval --data --stop-rule\n"
      "  no-improvement evaluates the other.\n\n",
      std::all_of(rc.begin(), rc.end(), [](const auto& r) { return !r.converged; }) ? "every network at the cap"
                                                                                   : "as trained",
      st.held_out_change, st.held_out_no_improvement);

  std::string csv = "epoch";
  for (const auto& g : st.networks) csv += "," + g + "_mse," + g + "_abs_change";
  csv += "\n";
  const std::size_t epochs = rc.empty() ? 0 : rc.front().epoch_mse.size();
  for (std::size_t e = 0; e < epochs; ++e) {
    csv += std::to_string(e + 1);
    for (const auto& r : rc) {
      const auto& h = r.epoch_mse;
      if (e >= h.size()) {
        csv += ",,";
        continue;
      }
      csv += "," + fmt("%.9g", h[e]) + "," + (e ? fmt("%.9g", std::abs(h[e] - h[e - 1])) : std::string());
    }
    csv += "\n";
  }
  write_file_atomic(o.out_dir + "/mlp_epoch_mse.csv", csv);
  std::string stops = "network,rule,epochs,stopped_by,final_mse\n";
  for (std::size_t n = 0; n < rc.size(); ++n) {
    for (const auto* r : {&rc[n], &rn[n]}) {
      stops += st.networks[n] + "," + (r == &rc[n] ? "change" : "no-improvement") + "," +
               std::to_string(r->epochs) + "," + (r->converged ? "rule" : "cap") + "," + fmt("%.9g", r->mse) + "\n";
    }
  }
  write_file_atomic(o.out_dir + "/mlp_stop_epochs.csv", stops);
  if (o.plot) {
    const std::string dir = o.out_dir, gp = dir + "/mlp_epoch_mse.gp", png = dir + "/mlp_epoch_mse.png";
    const std::string last = std::to_string(rc.size() - 1);
    const std::string script =
        "set terminal png size 1000,900\nset output '" + png + ".tmp'\nset datafile separator ','\n"
        "set datafile missing ''\nset termoption noenhanced\nset logscale y\nset grid\nset key outside right\n"
        "set multiplot layout 2,1\n"
        "set title 'Epoch MSE per network; points: where rule no-improvement stops'\n"
        "set xlabel 'epoch'\nset ylabel 'MSE'\n"
        "plot for [n=0:" + last + "] '" + dir + "/mlp_epoch_mse.csv' using 1:(column(2+2*n)) with lines title columnheader(2+2*n), '" +
        dir + "/mlp_stop_epochs.csv' using 3:(strcol(2) eq 'no-improvement' ? $5 : NaN) with points pt 7 ps 1.5 title 'no-improvement stop'\n"
        "set title '|MSE(e) - MSE(e-1)| per network; rule change needs 20 in a row under the line'\n"
        "set ylabel '|dMSE|'\n"
        "plot for [n=0:" + last + "] '" + dir + "/mlp_epoch_mse.csv' using 1:(column(3+2*n)) with lines title columnheader(3+2*n), " +
        fmt("%g", change.tolerance) + " with lines lw 3 lc rgb 'black' title 'tolerance'\n"
        "unset multiplot\n";
    write_file_atomic(gp, script);
    if (std::system(("gnuplot '" + gp + "' 2>&1").c_str()) != 0) {
      std::remove((png + ".tmp").c_str());
      throw Error("gnuplot failed on " + gp + " (is gnuplot-nox installed? deploy/setup.sh)");
    }
    replace_file_atomic(png + ".tmp", png);
  }
  log::info("wrote mlp_epoch_mse.csv, mlp_stop_epochs.csv", o.plot ? ", mlp_epoch_mse.png" : "", " in ",
            o.out_dir);
  return app::kExitOk;
}

// ---- Paper 1: evidence by geometry (teleop/evaluation/paper1.hpp, docs/evaluation.md) ----

std::vector<hand_geometry::HumanHandModel> table_hands() {
  std::vector<hand_geometry::HumanHandModel> hands;
  for (const auto& h : synthetic::kClassificationTesters) {
    hand_geometry::HumanHandModel m;
    m.length_m = h.length_cm / 100.0;
    m.breadth_m = h.width_cm / 100.0;
    hands.push_back(m);
  }
  return hands;
}

/// The joint-space config the SIMULATED glove is calibrated for: every channel's x_min/x_max
/// are the sensor model's.
mapping::JointSpaceConfig calibrated_for(mapping::JointSpaceConfig js, const synthetic::GloveSensorModel& g) {
  for (auto& r : js.channel_ranges) r = {g.x_min_counts, g.x_max_counts};
  return js;
}

void fingertip_table(const std::string& title, const std::vector<evaluation::paper1::FingertipRow>& rows,
                     std::string& csv, const std::string& source) {
  std::string t = title + "\n  " + pad("performed", 14) + pad("samples", 9) +
                  "joint-space: thumb pairs  all pairs   copying: thumb pairs  all pairs   ratio (all)\n";
  for (const auto& r : rows) {
    t += "  " + pad(r.label, 14) + pad(std::to_string(r.samples), 9) +
         fmt("%20.3f", r.joint_space.thumb()) + fmt("%11.3f", r.joint_space.all()) +
         fmt("%21.3f", r.copying.thumb()) + fmt("%11.3f", r.copying.all()) +
         fmt("%13.2f", r.joint_space.all() / r.copying.all()) + "\n";
    for (std::size_t p = 0; p < hand_geometry::kTipPairs; ++p) {
      csv += source + "," + r.label + "," + hand_geometry::tip_pair_name(p) + "," +
             fmt("%.6f", r.joint_space.pair[p].value()) + "," + fmt("%.6f", r.copying.pair[p].value()) +
             "," + std::to_string(r.samples) + "\n";
    }
  }
  std::printf("%s\n", t.c_str());
}

int run_paper1(const Options& o, const config::MappingConfig& config) {
  namespace p1 = evaluation::paper1;
  std::filesystem::create_directories(o.out_dir);
  const synthetic::GloveSensorModel glove;
  const hand_geometry::SahHandModel sah;
  const auto hands = table_hands();
  std::printf(
      "Paper 1, by geometry. Every table compares paper 1's method with something it did not make:\n"
      "  - fingertips: the human hand's fingertip distances (Buchholz et al. 1992 segment ratios, the\n"
      "    operator's posture) against the SAH's (DLR Hand II link lengths; palm layout ASSUMED) in the\n"
      "    commanded joints; the baseline is plain joint-to-joint copying. The truth is the human hand's\n"
      "    geometry, not the mapping's output.\n"
      "  - recognition: postures of a hand model closing on objects (Cutkosky's grasp types), made without\n"
      "    reading Fig. 14's rules, Fig. 20's edges or Table I; the truth is the grasp the hand performed.\n"
      "  - collisions: Algorithm 5's paths on the SAH capsule model (FCL); the truth is geometry.\n"
      "  Hands: the five of paper 2's Table I (paper 1 gives none). Everything here is SIMULATED but the\n"
      "  recorded sessions (--session).\n\n");

  // 1. The fingertip criterion.
  std::string csv = "source,performed,pair,joint_space_error,copying_error,samples\n";
  const auto samples = p1::simulated_session(hands, glove, 200, static_cast<std::uint64_t>(o.seed));
  const auto js = calibrated_for(config.joint_space, glove);
  std::uint64_t refused = 0;
  fingertip_table(
      "Fingertip criterion (paper 1, Sec. III): |human - SAH| of the fingertip distances divided by each hand's\n"
      "  finger length (index finger's phalanges), mean over samples; SIMULATED operators (hands of Table I), every\n"
      "  grasp from open to contact (11 postures) and 200 random free-motion postures per hand; lower is closer",
      p1::fingertip_criterion(samples, js, sah, &refused), csv, "simulated");
  for (const std::string& dir : o.sessions) {
    std::vector<p1::HandSample> rec;
    const hand_geometry::HumanHandModel hand;  // the operator's hand is not in the session: 18.3 x 10.5 cm
    for (const auto& g : session::read_glove(dir)) {
      if (g.model != GLOVE_CYBERGLOVE_RAW22) continue;
      const auto norm = mapping::normalise_glove(g.values, config.joint_space);
      if (!norm) continue;
      rec.push_back({g.values, p1::posture_from_normalised(*norm, glove), hand,
                     g.performed == 0 ? std::string("GT 0") : "performed " + std::to_string(g.performed)});
    }
    if (rec.empty()) throw Error(dir + ": no CyberGlove sample (22 raw channels) to evaluate");
    fingertip_table("Fingertip criterion on the recorded session " + dir + " (" + std::to_string(rec.size()) +
                        " CyberGlove samples; human posture read through the sensor model's angle ranges,\n"
                        "  the configured calibration; hand assumed 18.3 x 10.5 cm)",
                    p1::fingertip_criterion(rec, config.joint_space, sah), csv, dir);
  }
  write_file_atomic(o.out_dir + "/paper1_fingertips.csv", csv);

  // 2. Recognition by geometry.
  p1::RecognitionOptions ro;
  ro.hands = hands;
  ro.glove = glove;
  ro.seed = static_cast<std::uint64_t>(o.seed);
  const auto conf = p1::recognition_by_geometry(config.fuzzy, js, ro);
  std::string t =
      "Recognition by geometry (paper 1, Sec. IV-B): performed grasp (a hand model closing on an object) x GT\n"
      "  recognised, closed postures; power (a cylinder wrap) should give GT 0, paper 1 recognises precision grasps\n"
      "  " + pad("performed", 10);
  std::string rcsv = "performed";
  for (int gt = 0; gt <= 9; ++gt) {
    const std::string h = gt == 0 ? "0" : std::string(mapping::grasp_name(mapping::grasp_at(static_cast<std::size_t>(gt - 1))));
    t += std::string(7 - std::min<std::size_t>(6, h.size()), ' ') + h;
    rcsv += "," + h;
  }
  t += "   recall\n";
  rcsv += ",recall_percent\n";
  for (int r = 0; r < synthetic::kCutkoskyGrasps; ++r) {
    const std::string name = synthetic::cutkosky_name(static_cast<synthetic::CutkoskyGrasp>(r));
    t += "  " + pad(name, 10);
    rcsv += name;
    for (int gt = 0; gt <= 9; ++gt) {
      t += fmt("%7.0f", static_cast<double>(conf.counts[static_cast<std::size_t>(r)][static_cast<std::size_t>(gt)]));
      rcsv += "," + std::to_string(conf.counts[static_cast<std::size_t>(r)][static_cast<std::size_t>(gt)]);
    }
    t += cell("%.1f", conf.recall_percent(r), 8) + " %\n";
    rcsv += "," + fmt("%.2f", conf.recall_percent(r)) + "\n";
  }
  t += "  accuracy " + fmt("%.1f", conf.accuracy_percent()) + " %; " + std::to_string(conf.unreached) +
       " trials whose object the hand could not reach are left out\n";
  std::printf("%s\n", t.c_str());
  write_file_atomic(o.out_dir + "/paper1_recognition.csv", rcsv);

  // 3. Collisions along the pose paths.
  std::string c = "Collisions along Algorithm 5's paths (k = 0, 0.05, ..., 1) on the SAH capsule model (FCL; thumb mount,\n"
                  "  palm layout and link radii ASSUMED, link lengths published)\n";
  std::string ccsv = "grasp,samples,colliding_samples,deepest_mm,pairs\n";
  for (const auto& p : p1::pose_path_collisions(config.poses, sah)) {
    std::string pairs;
    for (const auto& x : p.pairs) pairs += (pairs.empty() ? "" : "; ") + x;
    c += "  " + pad(p.grasp, 8) + fmt("%3.0f", p.colliding_samples) + " of " + std::to_string(p.samples) +
         " poses collide, deepest " + fmt("%.1f", p.deepest_m * 1e3) + " mm" + (pairs.empty() ? "" : ": " + pairs) + "\n";
    ccsv += p.grasp + "," + std::to_string(p.samples) + "," + std::to_string(p.colliding_samples) + "," +
            fmt("%.3f", p.deepest_m * 1e3) + ",\"" + pairs + "\"\n";
  }
  c += "  Paper 2's waypoint playback is not checked: the ADAPT hand's kinematics are not published (paper 2 says\n"
       "  accurate modelling of the compliant hand is difficult), so there is no model to collide.\n";
  std::printf("%s\n", c.c_str());
  write_file_atomic(o.out_dir + "/paper1_collisions.csv", ccsv);
  log::info("wrote paper1_fingertips.csv, paper1_recognition.csv, paper1_collisions.csv in ", o.out_dir,
            refused ? " (" + std::to_string(refused) + " samples refused)" : std::string());
  return app::kExitOk;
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
                     "labelled data sets of at least 2 operators: leave-one-operator-out, or "
                     "--train one expert (models trained here; the configured models are not used)");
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
                 "with --data or --mlp-stop: the direct model's training stops here at the latest")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000000));
  cli.add_flag("--mlp-stop", o.mlp_stop,
               "paper 2's MLP stop rule epoch by epoch on the SIMULATED expert's pairs: the words "
               "read literally (never fires) and as no-improvement (docs/evaluation.md)")
      ->excludes(data);
  cli.add_option("--stop-rule", o.mlp.stop_rule,
                 "with --data: the direct model's stop rule, change (teleop-train's) or no-improvement")
      ->transform(CLI::CheckedTransformer(
          std::map<std::string, learning::StopRule>{{"change", learning::StopRule::kChange},
                                                    {"no-improvement", learning::StopRule::kNoImprovement}},
          CLI::ignore_case))
      ->needs(data);
  cli.add_option("--train", o.train_operator,
                 "with --data: train on this operator's data sets only (paper 2's one expert) and "
                 "evaluate on each other operator")
      ->needs(data);
  cli.add_flag("!--no-plot", o.plot, "skip the PNG plot");
  CLI::Option* p1 = cli.add_flag("--paper1", o.paper1,
                                 "paper 1's evidence by geometry: fingertip criterion, recognition of a hand "
                                 "model's grasps, collisions of the pose paths (docs/evaluation.md)")
                        ->excludes(data);
  cli.add_option("--session", o.sessions,
                 "with --paper1: recorded sessions (glove.csv or the folder) for the fingertip criterion")
      ->needs(p1);
  return app::run(cli, argc, argv, "eval", common, app::kExitFailure, [&]() -> int {
    const config::MappingConfig config = config::load_mapping_config(common.config);
    const auto& l = config.learned;
    if (o.paper1) return eval::run_paper1(o, config);
    if (o.mlp_stop) return eval::run_mlp_stop(o, l);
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
