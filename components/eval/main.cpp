// teleop-eval: reruns paper 2's motion-mapping experiments (Section III-A) on SIMULATED
// testers (teleop::synthetic, the hand sizes of Tables I and II) with the configured models:
//
//   1. classification accuracy against progress, in bins of 10 %, for the five testers of
//      Table I (each performs every gesture from open to closed, repeatedly);
//   2. the spread of the final robot commands across the five testers of Table II for the
//      gesture-based and the direct mapping (the paper's Fig. 3 comparison), for the
//      semi-power and precision gestures.
//
// Prints both tables, and writes classification_accuracy.csv, mapping_spread.csv and
// classification_accuracy.png (gnuplot) into --out-dir.

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "teleop/app/app.hpp"
#include "teleop/config/mapping_config.hpp"
#include "teleop/core/file.hpp"
#include "teleop/core/log.hpp"
#include "teleop/gesture/direct.hpp"
#include "teleop/gesture/gesture.hpp"
#include "teleop/synthetic/synthetic_gesture.hpp"

namespace teleop::eval {
namespace {

constexpr int kBins = 10;

struct Options {
  std::string out_dir;
  int seed = 7;
  int repetitions = 10;  // per tester and gesture
  int samples = 101;     // per sweep from open to closed
  bool plot = true;
};

void write_file(const std::string& path, const std::string& text) { write_file_atomic(path, text); }

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

synthetic::GestureOperator tester(const Options& o, int experiment, std::size_t i,
                                  const synthetic::HandSize& hand) {
  synthetic::GestureOperatorConfig c;
  c.seed =
      static_cast<std::uint64_t>(o.seed) * 1000 + static_cast<std::uint64_t>(experiment * 100) + i;
  c.hand = hand;
  return synthetic::GestureOperator(c);
}

/// Experiment 1. accuracy[tester][bin]; the last tester column is all testers.
void classification(const Options& o, const gesture::GestureMapping& mapping) {
  const std::size_t testers = synthetic::kClassificationTesters.size();
  std::vector<std::vector<long>> right(testers + 1, std::vector<long>(kBins, 0));
  std::vector<std::vector<long>> total(testers + 1, std::vector<long>(kBins, 0));
  for (std::size_t t = 0; t < testers; ++t) {
    auto op = tester(o, 1, t, synthetic::kClassificationTesters[t]);
    for (int g = 1; g <= synthetic::kGestureCount; ++g) {
      for (int r = 0; r < o.repetitions; ++r) {
        op.start_repetition();
        for (int k = 0; k < o.samples; ++k) {
          const double p = static_cast<double>(k) / (o.samples - 1);
          const auto x = op.sample(g, p);
          const int bin = std::min(kBins - 1, static_cast<int>(p * kBins));
          const bool ok = static_cast<int>(mapping.classify(x)) == g;
          for (const std::size_t col : {t, testers}) {
            right[col][static_cast<std::size_t>(bin)] += ok ? 1 : 0;
            ++total[col][static_cast<std::size_t>(bin)];
          }
        }
      }
    }
  }
  std::string csv = "progress_bin_lo,progress_bin_hi";
  std::string table =
      "Classification accuracy (%) against progress, testers of Table I "
      "(SIMULATED; length x width in cm)\n  progress ";
  for (std::size_t t = 0; t < testers; ++t) {
    const auto& h = synthetic::kClassificationTesters[t];
    csv += ",tester" + std::to_string(t + 1);
    table += "  T" + std::to_string(t + 1) + " " + fmt("%.1f", h.length_cm) + "x" +
             fmt("%.1f", h.width_cm);
  }
  csv += ",all\n";
  table += "      all\n";
  for (int b = 0; b < kBins; ++b) {
    csv += std::to_string(b * 10) + "," + std::to_string(b * 10 + 10);
    table += "  " + fmt("%3.0f", b * 10.0) + "-" + fmt("%3.0f", b * 10.0 + 10) + "%";
    for (std::size_t t = 0; t <= testers; ++t) {
      const auto bi = static_cast<std::size_t>(b);
      const double acc =
          100.0 * static_cast<double>(right[t][bi]) / static_cast<double>(total[t][bi]);
      csv += "," + fmt("%.2f", acc);
      table += fmt("%13.1f", acc);
    }
    csv += "\n";
    table += "\n";
  }
  std::printf("%s\n", table.c_str());
  write_file(o.out_dir + "/classification_accuracy.csv", csv);
}

double rms(const gesture::Motors& a, const gesture::Motors& b) {
  double s = 0.0;
  for (std::size_t m = 0; m < a.size(); ++m) s += (a[m] - b[m]) * (a[m] - b[m]);
  return std::sqrt(s / static_cast<double>(a.size()));
}

/// Experiment 2: every tester closes semi-power and precision fully; the final commands of
/// both mappings against the gesture's closed waypoint (the robot grasp the operator means).
void spread(const Options& o, const gesture::GestureMapping& gm, const gesture::DirectMapping& dm,
            const gesture::Waypoints& waypoints) {
  const std::size_t testers = synthetic::kMappingTesters.size();
  std::string csv = "gesture,method,tester,length_cm,width_cm,error_rms,final_command_mean\n";
  std::string table =
      "Final robot commands across the testers of Table II (SIMULATED): RMS error to the "
      "gesture's closed waypoint (motor units 0..1), and the spread across testers\n"
      "  gesture     method    ";
  for (std::size_t t = 0; t < testers; ++t) table += "     T" + std::to_string(t + 1);
  table += "    mean  spread  gesture/direct\n";
  for (const gesture::Gesture g : {gesture::Gesture::kSemiPower, gesture::Gesture::kPrecision}) {
    const gesture::Motors ref = waypoints[gesture::index_of(g)][gesture::kWaypoints - 1];
    double mean_error[2] = {0, 0};
    std::string rows[2];
    for (int method = 0; method < 2; ++method) {
      std::vector<gesture::Motors> finals(testers);
      char name[32];
      std::snprintf(name, sizeof name, "  %-11s %-9s",
                    std::string(gesture::gesture_name(g)).c_str(),
                    method == 0 ? "gesture" : "direct");
      rows[method] = name;
      for (std::size_t t = 0; t < testers; ++t) {
        auto op = tester(o, 2, t, synthetic::kMappingTesters[t]);
        gesture::Motors sum{};
        double err = 0.0;
        for (int r = 0; r < o.repetitions; ++r) {
          op.start_repetition();
          const auto x = op.sample(static_cast<int>(g), 1.0);
          const auto res = method == 0 ? gm.map(x) : dm.map(x);
          if (!res) throw Error("a synthetic sample was refused");
          err += rms(res->motors, ref);
          for (std::size_t m = 0; m < gesture::kMotors; ++m) sum[m] += res->motors[m];
        }
        err /= o.repetitions;
        for (double& v : sum) v /= o.repetitions;
        finals[t] = sum;
        mean_error[method] += err / static_cast<double>(testers);
        rows[method] += fmt("%7.3f", err);
        double mean_cmd = 0.0;
        for (const double v : sum) mean_cmd += v / static_cast<double>(gesture::kMotors);
        csv += std::string(gesture::gesture_name(g)) + "," + (method == 0 ? "gesture" : "direct") +
               "," + std::to_string(t + 1) + "," +
               fmt("%.1f", synthetic::kMappingTesters[t].length_cm) + "," +
               fmt("%.1f", synthetic::kMappingTesters[t].width_cm) + "," + fmt("%.6f", err) + "," +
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
      rows[method] += fmt("%8.3f", mean_error[method]) + fmt("%8.3f", spread_all);
      csv += std::string(gesture::gesture_name(g)) + "," + (method == 0 ? "gesture" : "direct") +
             ",spread,,," + fmt("%.6f", spread_all) + ",\n";
    }
    rows[0] += fmt("%12.1f %%", 100.0 * mean_error[0] / mean_error[1]);
    table += rows[0] + "\n" + rows[1] + "\n";
  }
  std::printf("%s\n", table.c_str());
  write_file(o.out_dir + "/mapping_spread.csv", csv);
}

void plot(const Options& o) {
  const std::string png = o.out_dir + "/classification_accuracy.png";
  const std::string script = o.out_dir + "/classification_accuracy.gp";
  std::string gp =
      "set terminal png size 800,500\nset output '" + png +
      ".tmp'\n"
      "set datafile separator ','\nset key bottom right\n"
      "set title 'Classification accuracy against progress (SIMULATED testers of Table I)'\n"
      "set xlabel 'gesture progress (%)'\nset ylabel 'accuracy (%)'\n"
      "set yrange [0:105]\nset xrange [0:100]\nset grid\n"
      "plot for [c=3:7] '" +
      o.out_dir +
      "/classification_accuracy.csv' using (($1+$2)/2):c "
      "with linespoints title columnheader(c), '" +
      o.out_dir +
      "/classification_accuracy.csv' using (($1+$2)/2):8 with linespoints lw 3 title 'all'\n";
  write_file(script, gp);
  const std::string cmd = "gnuplot '" + script + "' 2>&1";
  if (std::system(cmd.c_str()) != 0) {
    std::remove((png + ".tmp").c_str());
    throw Error("gnuplot failed on " + script + " (is gnuplot-nox installed? deploy/setup.sh)");
  }
  replace_file_atomic(png + ".tmp", png);
}

}  // namespace
}  // namespace teleop::eval

int main(int argc, char** argv) {
  using namespace teleop;
  CLI::App cli{
      "teleop-eval: paper 2's motion-mapping experiments on SIMULATED testers "
      "(classification accuracy against progress; gesture vs direct command spread)"};
  app::CommonOptions common;
  app::add_common_options(cli, common);
  eval::Options o;
  cli.add_option("--out-dir", o.out_dir, "where the CSV files and the PNG plot go")->required();
  cli.add_option("--seed", o.seed, "seed of the synthetic testers")
      ->capture_default_str()
      ->check(CLI::Range(0, 1 << 20));
  cli.add_option("--repetitions", o.repetitions, "repetitions per tester and gesture")
      ->capture_default_str()
      ->check(CLI::Range(1, 10000));
  cli.add_option("--samples", o.samples, "samples per sweep from open to closed")
      ->capture_default_str()
      ->check(CLI::Range(10, 100000));
  cli.add_flag("!--no-plot", o.plot, "skip the PNG plot");
  return app::run(cli, argc, argv, "eval", common, app::kExitFailure, [&] {
    const config::MappingConfig config = config::load_mapping_config(common.config);
    const auto& l = config.learned;
    const gesture::GestureMapping gm(gesture::load_gesture_model(l.gesture_model), l.waypoints);
    const gesture::DirectMapping dm(gesture::load_direct_model(l.direct_model), l.groups,
                                    l.direct_model);
    std::filesystem::create_directories(o.out_dir);
    eval::classification(o, gm);
    eval::spread(o, gm, dm, l.waypoints);
    if (o.plot) eval::plot(o);
    log::info("wrote classification_accuracy.csv, mapping_spread.csv",
              o.plot ? ", classification_accuracy.png" : "", " in ", o.out_dir);
    return app::kExitOk;
  });
}
