#pragma once
// A small multilayer perceptron regressor trained with Adam (paper 2, Appendix A: hidden
// layers 32-64-32, learning rate 0.008, stop when the MSE changes by less than 1e-6 for 20
// consecutive epochs, seed 42). ReLU hidden units, a linear output layer; inputs and outputs
// are standardised with the training set's mean and deviation, which the model keeps.
//
// Written out in plain loops over doubles rather than on a BLAS: one thread, a fixed
// summation order and a seeded generator whose stream the C++ standard fixes
// (std::mt19937_64), so the same data and seed give the same weights, bit for bit, in every
// build (optimised, debug, sanitised) and the model file is the same bytes.

#include <Eigen/Dense>
#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "teleop/learning/model_file.hpp"

namespace teleop::learning {

/// When training stops (paper 2, Appendix A: "the training is stopped when MSE loss changes are
/// smaller than 1e-6 for 20 consecutive epochs"; docs/evaluation.md shows both readings' loss
/// histories).
enum class StopRule {
  /// The words read literally: |MSE(e) - MSE(e-1)| < tolerance in each of `patience` epochs in
  /// a row. What teleop-train uses (the shipped model files). On mini-batches at lr 0.008 the
  /// epoch MSE jitters by far more than 1e-6, and it never fires: every network runs to
  /// max_epochs.
  kChange,
  /// The words read as scikit-learn's MLPRegressor states its tol and n_iter_no_change: an
  /// epoch counts when its MSE is not below the lowest MSE of the epochs before it by at least
  /// `tolerance` (a rise counts too); `patience` such epochs in a row stop. It fires once
  /// the loss has stopped improving.
  kNoImprovement,
};

struct MlpConfig {
  std::vector<int> hidden{32, 64, 32};  // units of each hidden layer, each 1..256
  double learning_rate = 0.008;         // Adam's step size
  double tolerance = 1e-6;              // an epoch whose MSE changed by less counts as still
  int patience = 20;                    // ... and this many such epochs in a row stop training
  int max_epochs = 1000;                // stop here at the latest
  StopRule stop_rule = StopRule::kChange;
  int batch_size = 50;                  // samples per Adam step (0: the whole set)
  std::uint64_t seed = 42;              // weights' initialisation and the batches' shuffle
};

struct MlpTrainReport {
  int epochs = 0;
  double mse = 0.0;        // last epoch's mean squared error, in standardised outputs
  bool converged = false;  // stopped by the stop rule, not by max_epochs
  std::vector<double> epoch_mse;  // every epoch's MSE, in order (the stop rule's input)
};

/// The stop rule on the MSE of the epochs so far (epoch_mse[0] is epoch 1's): true when training
/// stops after the last of them. train_mlp calls exactly this after every epoch.
bool stop_rule_fires(StopRule rule, const std::vector<double>& epoch_mse, int patience,
                     double tolerance);
/// The epochs in a row, ending at the last one, that count toward `rule`'s patience.
int stop_rule_count(StopRule rule, const std::vector<double>& epoch_mse, double tolerance);
/// "change" or "no-improvement".
const char* stop_rule_name(StopRule rule);
/// Every rule by its stop_rule_name(): what the tools' --stop-rule option takes.
const std::map<std::string, StopRule>& stop_rules_by_name();

class Mlp {
 public:
  Mlp() = default;

  /// out = f(in); sizes must be inputs() and outputs() (no check: callers validate).
  void predict(std::span<const double> in, std::span<double> out) const;

  std::size_t inputs() const {
    return sizes_.empty() ? 0 : static_cast<std::size_t>(sizes_.front());
  }
  std::size_t outputs() const {
    return sizes_.empty() ? 0 : static_cast<std::size_t>(sizes_.back());
  }
  const std::vector<int>& layer_sizes() const { return sizes_; }

  /// Records of a model file (docs/mapping.md).
  void write(ModelWriter& w) const;
  /// @throws ModelError on bad dimensions or values.
  static Mlp read(ModelReader& r);

 private:
  friend Mlp train_mlp(const Eigen::MatrixXd&, const Eigen::MatrixXd&, const MlpConfig&,
                       MlpTrainReport*);
  std::vector<int> sizes_;              // inputs, hidden..., outputs
  std::vector<std::vector<double>> w_;  // per layer, inputs × outputs, row-major
  std::vector<std::vector<double>> b_;  // per layer, outputs
  std::vector<double> in_mean_, in_scale_, out_mean_, out_scale_;
};

/// Trains on x (n × inputs) -> y (n × outputs). Deterministic for a given config.
/// @throws Error on empty or mismatched data or a bad config.
Mlp train_mlp(const Eigen::MatrixXd& x, const Eigen::MatrixXd& y, const MlpConfig& config,
              MlpTrainReport* report = nullptr);

}  // namespace teleop::learning
