// teleop-train: trains paper 2's models and writes the model files, either on a SIMULATED
// data set made by the seeded synthetic operators (teleop::synthetic, the expert's hand of
// Tables I/II) or on labelled data sets (docs/dataset.md). Deterministic: the same seed, or
// the same data sets in the same order, and the same options give byte-identical model files,
// which is how config/models/ is made (docs/mapping.md):
//
//   teleop-train --seed 42 --out-dir config/models
//   teleop-train --data lab/alice lab/bob --out-dir models
//   teleop-train --seed 42 --stop-rule no-improvement --out-dir models   # the MLPs stop early

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include "teleop/app/app.hpp"
#include "teleop/config/mapping_config.hpp"
#include "teleop/core/file.hpp"
#include "teleop/core/format.hpp"
#include "teleop/core/log.hpp"
#include "teleop/dataset/dataset.hpp"
#include "teleop/evaluation/evaluation.hpp"
#include "teleop/gesture/training.hpp"
#include "teleop/synthetic/synthetic_gesture.hpp"

namespace teleop::train {
namespace {

struct Options {
  int seed = 42;
  std::string out_dir;
  std::string which = "both";
  std::string dataset_dir;
  std::vector<std::string> data;    // labelled data sets; empty: the synthetic data set
  int classifier_repetitions = 15;  // the paper: 15 repetitions ...
  int classifier_samples = 800;     // ... 800 samples per gesture
  int progress_repetitions = 10;    // 10 repetitions x 6 levels per gesture
  int direct_pairs = 250;           // 250 pairs
  std::string stop_rule = learning::stop_rule_name(learning::StopRule::kChange);
  learning::MlpConfig mlp;  // its stop_rule from `stop_rule`
};

Eigen::MatrixXd matrix(const auto& rows) {
  Eigen::MatrixXd m(static_cast<Eigen::Index>(rows.size()),
                    static_cast<Eigen::Index>(rows.empty() ? 0 : rows[0].size()));
  for (std::size_t i = 0; i < rows.size(); ++i) {
    for (std::size_t j = 0; j < rows[i].size(); ++j) {
      m(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = rows[i][j];
    }
  }
  return m;
}

void write_csv(const std::string& path, const std::string& header, const auto& x,
               const auto& extra) {
  std::string text = header + "\n";
  for (std::size_t i = 0; i < x.size(); ++i) {
    for (std::size_t j = 0; j < x[i].size(); ++j) {
      if (j) text += ',';
      append_double(text, x[i][j], 17);
    }
    text += extra(i);
    text += '\n';
  }
  write_file_atomic(path, text);
}

std::string columns(const char* prefix, std::size_t n) {
  std::string s;
  for (std::size_t i = 0; i < n; ++i) s += (i ? "," : "") + std::string(prefix) + std::to_string(i);
  return s;
}

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

int run(const Options& o, const config::LearnedMappingConfig& learned) {
  std::filesystem::create_directories(o.out_dir);
  // One SIMULATED expert per data set, each seeded from --seed.
  const auto expert = [&](int offset) {
    synthetic::GestureOperatorConfig c;
    c.seed = evaluation::training_operator_seed(o.seed, offset);
    c.hand = synthetic::kExpertHand;
    c.style_rad = 0.0;  // the expert defines the gestures
    return synthetic::GestureOperator(c);
  };
  if (o.which != "direct") {
    auto op1 = expert(1);
    const auto cls =
        synthetic::classification_data(op1, o.classifier_repetitions, o.classifier_samples);
    auto op2 = expert(2);
    const auto reg = synthetic::progress_data(op2, o.progress_repetitions);
    const auto t0 = std::chrono::steady_clock::now();
    const gesture::GestureModel model = gesture::train_gesture_model(
        matrix(cls.x), cls.gesture, matrix(reg.x), reg.gesture, reg.progress, {});
    const double train_s = seconds_since(t0);
    std::size_t right = 0;
    for (std::size_t i = 0; i < cls.x.size(); ++i) {
      right += model.classifier.predict(cls.x[i]) == cls.gesture[i] ? 1 : 0;
    }
    const std::string path = o.out_dir + "/gesture_manus.model";
    learning::write_model_text(path, gesture::gesture_model_text(model));
    log::info("gesture model: ", cls.x.size(), " classifier samples, ", reg.x.size(),
              " progress samples; ", model.classifier.support_vectors(), " support vectors, gamma ",
              model.classifier.gamma(), ", training accuracy ",
              100.0 * static_cast<double>(right) / static_cast<double>(cls.x.size()),
              " %; trained in ", train_s, " s -> ", path);
    if (!o.dataset_dir.empty()) {
      std::filesystem::create_directories(o.dataset_dir);
      write_csv(o.dataset_dir + "/classifier.csv", columns("a", 20) + ",gesture,progress", cls.x,
                [&](std::size_t i) {
                  return "," + std::to_string(cls.gesture[i]) + "," +
                         std::to_string(cls.progress[i]);
                });
      write_csv(o.dataset_dir + "/progress.csv", columns("a", 20) + ",gesture,progress", reg.x,
                [&](std::size_t i) {
                  return "," + std::to_string(reg.gesture[i]) + "," +
                         std::to_string(reg.progress[i]);
                });
    }
  }
  if (o.which != "gesture") {
    auto op3 = expert(3);
    const auto dd = synthetic::direct_data(op3, o.direct_pairs);
    std::vector<learning::MlpTrainReport> reports;
    const auto t0 = std::chrono::steady_clock::now();
    const gesture::DirectModel model =
        gesture::train_direct_model(matrix(dd.x), matrix(dd.y), learned.groups, o.mlp, &reports);
    const double train_s = seconds_since(t0);
    const std::string path = o.out_dir + "/direct_manus.model";
    learning::write_model_text(path, gesture::direct_model_text(model));
    for (std::size_t i = 0; i < reports.size(); ++i) {
      log::info("direct model, ", model.groups[i].name, ": ", reports[i].epochs, " epochs, MSE ",
                reports[i].mse, reports[i].converged ? " (stopped by rule " : " (max epochs; rule ",
                learning::stop_rule_name(o.mlp.stop_rule),
                reports[i].converged ? ")" : " never fired)");
    }
    log::info("direct model: ", dd.x.size(), " pairs, ", model.nets.size(),
              " networks; trained in ", train_s, " s -> ", path);
    if (!o.dataset_dir.empty()) {
      std::filesystem::create_directories(o.dataset_dir);
      write_csv(o.dataset_dir + "/direct.csv", columns("a", 20) + "," + columns("m", 12), dd.x,
                [&](std::size_t i) {
                  std::string s;
                  for (const double v : dd.y[i]) {
                    s += ',';
                    append_double(s, v, 17);
                  }
                  return s;
                });
    }
  }
  return app::kExitOk;
}

/// Training on labelled data sets: every data set read and checked first, then both models
/// on all of their samples, in the order given.
int run_data(const Options& o, const config::LearnedMappingConfig& learned) {
  std::vector<dataset::Dataset> sets;
  try {
    sets = dataset::read_datasets(o.data);
    for (const dataset::Dataset& d : sets) {
      const dataset::Counts c = dataset::count(d.labels);
      log::info("data set ", d.dir, ": operator ", d.info.operator_name, ", ", d.glove.size(),
                " glove samples; labels: ", c.classifier, " classifier, ", c.progress,
                " progress, ", c.direct, " direct");
    }
  } catch (const Error& e) {
    log::error("data set refused: ", e.what());
    return app::kExitConfigError;
  }
  dataset::TrainingSet set;
  for (const dataset::Dataset& d : sets) set.append(d);
  std::filesystem::create_directories(o.out_dir);
  if (o.which != "direct") {
    log::info("training the gesture model on ", set.classifier_x.size(), " classifier samples and ",
              set.progress_x.size(), " progress holds ...");
    const auto t0 = std::chrono::steady_clock::now();
    const gesture::GestureModel model = evaluation::train_gesture(set);
    const double train_s = seconds_since(t0);
    std::size_t right = 0;
    for (std::size_t i = 0; i < set.classifier_x.size(); ++i) {
      right += model.classifier.predict(set.classifier_x[i]) == set.classifier_gesture[i] ? 1 : 0;
    }
    const std::string path = o.out_dir + "/gesture_manus.model";
    learning::write_model_text(path, gesture::gesture_model_text(model));
    log::info("gesture model: ", model.classifier.support_vectors(), " support vectors, gamma ",
              model.classifier.gamma(), ", training accuracy ",
              100.0 * static_cast<double>(right) / static_cast<double>(set.classifier_x.size()),
              " %; trained in ", train_s, " s -> ", path);
  }
  if (o.which != "gesture") {
    log::info("training the direct model on ", set.direct_x.size(), " direct pairs (",
              learned.groups.size(), " networks, at most ", o.mlp.max_epochs, " epochs) ...");
    std::vector<learning::MlpTrainReport> reports;
    const auto t0 = std::chrono::steady_clock::now();
    const gesture::DirectModel model =
        evaluation::train_direct(set, learned.groups, o.mlp, &reports);
    const double train_s = seconds_since(t0);
    const std::string path = o.out_dir + "/direct_manus.model";
    learning::write_model_text(path, gesture::direct_model_text(model));
    for (std::size_t i = 0; i < reports.size(); ++i) {
      log::info("direct model, ", model.groups[i].name, ": ", reports[i].epochs, " epochs, MSE ",
                reports[i].mse, reports[i].converged ? " (stopped by rule " : " (max epochs; rule ",
                learning::stop_rule_name(o.mlp.stop_rule),
                reports[i].converged ? ")" : " never fired)");
    }
    log::info("direct model: trained in ", train_s, " s -> ", path);
  }
  std::set<std::string> operators;
  for (const dataset::Dataset& d : sets) operators.insert(d.info.operator_name);
  log::info("trained on ", sets.size(), " data sets of ", operators.size(), " operators");
  return app::kExitOk;
}

}  // namespace
}  // namespace teleop::train

int main(int argc, char** argv) {
  using namespace teleop;
  CLI::App cli{
      "teleop-train: trains paper 2's gesture and direct models on labelled data sets "
      "(--data, docs/dataset.md) or on a SIMULATED data set from seeded synthetic operators "
      "(--seed); the same data and options give byte-identical files"};
  app::CommonOptions common;
  app::add_common_options(cli, common);
  train::Options o;
  CLI::Option* data = cli.add_option(
      "--data", o.data,
      "labelled data set folders to train on (docs/dataset.md), instead of the synthetic data");
  cli.add_option("--seed", o.seed, "seed of the synthetic data sets")
      ->capture_default_str()
      ->check(CLI::Range(0, 1 << 20))
      ->excludes(data);
  cli.add_option("--out-dir", o.out_dir, "where gesture_manus.model and direct_manus.model go")
      ->required();
  cli.add_option("--models", o.which, "which models: gesture, direct, both")
      ->check(CLI::IsMember({"gesture", "direct", "both"}))
      ->capture_default_str();
  cli.add_option("--write-dataset", o.dataset_dir,
                 "also write the synthetic training samples as plain CSV here (for a labelled "
                 "data set: teleop-dataset simulate)")
      ->excludes(data);
  cli.add_option("--classifier-repetitions", o.classifier_repetitions, "synthetic data only")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000))
      ->excludes(data);
  cli.add_option("--classifier-samples", o.classifier_samples, "per gesture; synthetic data only")
      ->capture_default_str()
      ->check(CLI::Range(3, 1000000))
      ->excludes(data);
  cli.add_option("--progress-repetitions", o.progress_repetitions, "synthetic data only")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000))
      ->excludes(data);
  cli.add_option("--direct-pairs", o.direct_pairs, "synthetic data only")
      ->capture_default_str()
      ->check(CLI::Range(2, 1000000))
      ->excludes(data);
  cli.add_option("--max-epochs", o.mlp.max_epochs, "MLP training stops here at the latest")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000000));
  cli.add_option("--stop-rule", o.stop_rule,
                 "the direct model's MLP stop rule (paper 2, Appendix A; docs/evaluation.md): "
                 "change (the words read literally: |MSE change| < 1e-6 in 20 epochs in a row; "
                 "never fires at lr 0.008, every network runs to --max-epochs; the shipped "
                 "models) or no-improvement (20 epochs in a row not 1e-6 below the best so far)")
      ->check(CLI::IsMember(learning::stop_rules_by_name()))
      ->capture_default_str();
  return app::run(cli, argc, argv, "train", common, app::kExitFailure, [&] {
    o.mlp.stop_rule = learning::stop_rules_by_name().at(o.stop_rule);
    const config::MappingConfig config = config::load_mapping_config(common.config);
    return o.data.empty() ? train::run(o, config.learned) : train::run_data(o, config.learned);
  });
}
