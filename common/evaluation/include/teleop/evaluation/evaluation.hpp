#pragma once
// The evaluation of paper 2's mappings (docs/mapping.md, "Evaluation"): the counts and means
// teleop-eval's tables are made of, training both models from labelled data sets, and
// leave-one-operator-out over data sets: for each operator, the models are trained on the
// other operators' data sets only and evaluated on that operator's.
//
// What is compared with what, on a held-out operator's labelled data set:
//   classifier motions  every sample's predicted gesture against the label's; its progress
//                       is its position in the motion (0 first sample .. 1 last, by seq);
//   progress holds      every sample's progress from the labelled gesture's regression
//                       against the label's level; both mappings' commands against the
//                       designed command of the labelled gesture at the labelled level
//                       (the waypoints' playback at it: what the protocol asked for);
//   direct pairs        both mappings' commands against the labelled motor setting m.
// Pure code (no clock, no I/O).

#include <array>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "teleop/dataset/dataset.hpp"
#include "teleop/gesture/direct.hpp"
#include "teleop/gesture/gesture.hpp"
#include "teleop/gesture/training.hpp"
#include "teleop/learning/mlp.hpp"

namespace teleop::evaluation {

inline constexpr int kBins = 10;  // progress bins of 10 %

/// Gesture ids 1..3: rows the truth, columns the prediction.
struct ConfusionMatrix {
  std::array<std::array<std::uint64_t, 3>, 3> counts{};
  /// Counts one sample; ids outside 1..3 are a broken invariant (TELEOP_DEMAND
  /// aborts, naming file and line).
  void add(int truth, int predicted);
  std::uint64_t total() const;
  std::uint64_t right() const;
  /// 100 * right / total; NaN when empty.
  double accuracy_percent() const;
  ConfusionMatrix& operator+=(const ConfusionMatrix& o);
};

/// Accuracy against progress: bin b holds progress in [b / 10, (b + 1) / 10), the last bin
/// also progress 1.
struct ProgressBins {
  std::array<std::uint64_t, kBins> right{};
  std::array<std::uint64_t, kBins> total{};
  static int bin_of(double progress);
  void add(double progress, bool correct);
  /// 100 * right / total of `bin`; NaN when the bin is empty.
  double percent(int bin) const;
  ProgressBins& operator+=(const ProgressBins& o);
};

/// A running mean; NaN when empty.
struct Mean {
  double sum = 0.0;
  std::uint64_t n = 0;
  void add(double v) {
    sum += v;
    ++n;
  }
  double value() const;
  Mean& operator+=(const Mean& o);
};

/// The root mean square over the 12 motors of a - b (motor units 0..1).
double rms_error(const gesture::Motors& a, const gesture::Motors& b);

// ---- Leave one operator out ----

struct Fold {
  std::string held_out;            // the operator evaluated
  std::vector<std::size_t> test;   // the data sets of that operator (indices)
  std::vector<std::size_t> train;  // every other data set
};
/// One fold per distinct operator name, in order of first appearance.
/// @throws teleop::Error with fewer than 2 distinct operators.
std::vector<Fold> leave_one_operator_out(std::span<const std::string> operators);
/// The operators of `sets`, in order.
std::vector<std::string> operators_of(std::span<const dataset::Dataset> sets);

/// The training set made of the data sets `indices` of `sets`, in that order.
dataset::TrainingSet training_set(std::span<const dataset::Dataset> sets,
                                  std::span<const std::size_t> indices);

struct Models {
  gesture::GestureModel gesture;
  gesture::DirectModel direct;
};
/// Trains the gesture model (SVM + progress regressions) and the direct model (one MLP per
/// group) on `set`, deterministically (teleop-train --data).
/// @throws teleop::Error when a gesture has no samples or the sizes do not fit.
gesture::GestureModel train_gesture(const dataset::TrainingSet& set,
                                    const gesture::GestureTraining& params = {});
gesture::DirectModel train_direct(const dataset::TrainingSet& set,
                                  const std::vector<gesture::FingerGroup>& groups,
                                  const learning::MlpConfig& mlp,
                                  std::vector<learning::MlpTrainReport>* reports = nullptr);

/// What one held-out operator's data sets give.
struct OperatorResult {
  std::string operator_name;
  ConfusionMatrix confusion;                      // classifier motions' samples
  ProgressBins accuracy;                          // the same, by position in the motion
  std::array<Mean, 3> progress_error{};           // |p - level| on holds, per gesture
  std::array<Mean, 6> progress_error_by_level{};  // the same, per level of kLevels
  Mean holds_gesture;  // RMS error to the designed command, holds' samples, gesture mapping
  Mean holds_direct;   // ... direct mapping
  Mean pairs_gesture;  // RMS error to the labelled m, direct pairs' samples, gesture mapping
  Mean pairs_direct;   // ... direct mapping
};

/// Evaluates the mappings on the labelled data sets `held_out` (see the top of this file).
/// @throws teleop::Error when a mapping refuses a labelled sample.
OperatorResult evaluate(const std::string& operator_name,
                        std::span<const dataset::Dataset* const> held_out,
                        const gesture::GestureMapping& gesture_mapping,
                        const gesture::DirectMapping& direct_mapping,
                        const gesture::Waypoints& waypoints);

/// Trains a fold's models on its training set (real training, or a test's recorder).
using Trainer = std::function<Models(const Fold&, const dataset::TrainingSet&)>;
/// Leave-one-operator-out: for each fold, `train` gets the training set of the other
/// operators' data sets only, and its models are evaluated on the held-out operator's.
std::vector<OperatorResult> leave_one_operator_out_evaluation(
    std::span<const dataset::Dataset> sets, const Trainer& train,
    const gesture::Waypoints& waypoints, const std::vector<gesture::FingerGroup>& groups);

/// Train on one expert, evaluate on each of the others (paper 2, Section II-A: "trained on one
/// expert and applied to other users"): one fold per other operator, each with the data sets
/// of `train_operator` only as its training set.
/// @throws teleop::Error when no data set is `train_operator`'s or no other operator exists.
std::vector<Fold> train_on_one(std::span<const std::string> operators,
                               const std::string& train_operator);
/// train_on_one's evaluation: the models are trained once, on `train_operator`'s data sets
/// only, and evaluated on every other operator's.
std::vector<OperatorResult> train_on_one_evaluation(
    std::span<const dataset::Dataset> sets, const std::string& train_operator,
    const Trainer& train, const gesture::Waypoints& waypoints,
    const std::vector<gesture::FingerGroup>& groups);

/// What a network's loss history says about paper 2's stop rule read literally
/// (learning::StopRule::kChange): the epoch-to-epoch changes |MSE(e) - MSE(e-1)|.
struct LossHistoryStats {
  double median_abs_change = 0.0;  // NaN with fewer than 2 epochs
  double min_abs_change = 0.0;     // NaN with fewer than 2 epochs
  int below = 0;                   // changes under the tolerance
  int longest_run = 0;             // the most of them in a row (the rule needs `patience`)
};
LossHistoryStats loss_history_stats(const std::vector<double>& epoch_mse, double tolerance);

/// Paper 2's MLP stop rule under both readings (learning::StopRule), on teleop-train --seed 42's
/// SIMULATED expert pairs (operator 3 of seed 42, the expert's hand, `pairs` pairs); both
/// direct models are scored on a held-out SIMULATED operator's pairs (Table II's tester 1 of
/// tester_seed(seed, 2, 0)), which neither was trained on. `mlp`'s stop_rule is ignored.
struct StopRuleStudy {
  std::size_t pairs = 0;
  std::vector<std::string> networks;  // the finger groups' names
  std::vector<learning::MlpTrainReport> change, no_improvement;  // per network
  double held_out_change = 0.0, held_out_no_improvement = 0.0;   // RMS motor error, 0..1
};
StopRuleStudy stop_rule_study(const learning::MlpConfig& mlp,
                              const std::vector<gesture::FingerGroup>& groups, int seed,
                              int pairs = 250);

// ---- The synthetic evaluation ----

/// The seed of teleop-train's SIMULATED training operator `k` (1 classifier, 2 progress,
/// 3 direct data) for --seed `seed`: seed * 1000 + k.
std::uint64_t training_operator_seed(int seed, int k);
/// The seed of teleop-eval's SIMULATED tester `tester` (0..4) of `experiment` (1 Table I,
/// 2 Table II) for --seed `seed`: seed * 1000 + 100 * experiment + tester, never a training
/// operator's seed whatever the two --seed values (100..204 against 1..3 modulo 1000).
std::uint64_t tester_seed(int seed, int experiment, std::size_t tester);

/// The command a SIMULATED tester means performing `gesture` at progress p: the SIMULATED
/// signal mixer's mirrored command of the gesture as defined (the nominal hand's pose at p),
/// known to the generator, made by neither mapping.
gesture::Motors synthetic_target(int gesture, double p);

}  // namespace teleop::evaluation
