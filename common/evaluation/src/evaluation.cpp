#include "teleop/evaluation/evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "teleop/core/demand.hpp"
#include "teleop/core/error.hpp"
#include "teleop/gesture/training.hpp"
#include "teleop/synthetic/synthetic_gesture.hpp"

namespace teleop::evaluation {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

template <std::size_t N>
Eigen::MatrixXd matrix(const std::vector<std::array<double, N>>& rows) {
  Eigen::MatrixXd m(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(N));
  for (std::size_t i = 0; i < rows.size(); ++i) {
    for (std::size_t j = 0; j < N; ++j) {
      m(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = rows[i][j];
    }
  }
  return m;
}

gesture::Motors motors_of(const dataset::Motors& m) {
  gesture::Motors out{};
  std::copy(m.begin(), m.end(), out.begin());
  return out;
}

}  // namespace

int ProgressBins::bin_of(double progress) {
  const double p = std::clamp(progress, 0.0, 1.0);
  return std::min(kBins - 1, static_cast<int>(p * kBins));
}

void ProgressBins::add(double progress, bool correct) {
  const auto b = static_cast<std::size_t>(bin_of(progress));
  ++total[b];
  right[b] += correct ? 1 : 0;
}

double ProgressBins::percent(int bin) const {
  const auto b = static_cast<std::size_t>(bin);
  return total[b] == 0 ? kNaN
                       : 100.0 * static_cast<double>(right[b]) / static_cast<double>(total[b]);
}

ProgressBins& ProgressBins::operator+=(const ProgressBins& o) {
  for (std::size_t b = 0; b < static_cast<std::size_t>(kBins); ++b) {
    right[b] += o.right[b];
    total[b] += o.total[b];
  }
  return *this;
}

double Mean::value() const { return n == 0 ? kNaN : sum / static_cast<double>(n); }

Mean& Mean::operator+=(const Mean& o) {
  sum += o.sum;
  n += o.n;
  return *this;
}

double rms_error(const gesture::Motors& a, const gesture::Motors& b) {
  double s = 0.0;
  for (std::size_t m = 0; m < a.size(); ++m) s += (a[m] - b[m]) * (a[m] - b[m]);
  return std::sqrt(s / static_cast<double>(a.size()));
}

std::vector<Fold> leave_one_operator_out(std::span<const std::string> operators) {
  std::vector<Fold> folds;
  for (std::size_t i = 0; i < operators.size(); ++i) {
    const auto it = std::find_if(folds.begin(), folds.end(),
                                 [&](const Fold& f) { return f.held_out == operators[i]; });
    if (it == folds.end()) folds.push_back({operators[i], {}, {}});
  }
  if (folds.size() < 2) {
    throw Error("leave-one-operator-out needs data sets of at least 2 operators, got " +
                std::to_string(folds.size()) +
                (folds.empty() ? std::string() : " ('" + folds.front().held_out + "')"));
  }
  for (Fold& f : folds) {
    for (std::size_t i = 0; i < operators.size(); ++i) {
      (operators[i] == f.held_out ? f.test : f.train).push_back(i);
    }
  }
  return folds;
}

std::vector<std::string> operators_of(std::span<const dataset::Dataset> sets) {
  std::vector<std::string> out;
  for (const dataset::Dataset& d : sets) out.push_back(d.info.operator_name);
  return out;
}

dataset::TrainingSet training_set(std::span<const dataset::Dataset> sets,
                                  std::span<const std::size_t> indices) {
  dataset::TrainingSet t;
  for (const std::size_t i : indices) t.append(sets[i]);
  return t;
}

gesture::GestureModel train_gesture(const dataset::TrainingSet& set,
                                    const gesture::GestureTraining& params) {
  if (set.classifier_x.empty() || set.progress_x.empty()) {
    throw Error("gesture training: no classifier or no progress samples");
  }
  return gesture::train_gesture_model(matrix(set.classifier_x), set.classifier_gesture,
                                      matrix(set.progress_x), set.progress_gesture,
                                      set.progress_level, params);
}

gesture::DirectModel train_direct(const dataset::TrainingSet& set,
                                  const std::vector<gesture::FingerGroup>& groups,
                                  const learning::MlpConfig& mlp,
                                  std::vector<learning::MlpTrainReport>* reports) {
  if (set.direct_x.empty()) throw Error("direct training: no direct pairs");
  return gesture::train_direct_model(matrix(set.direct_x), matrix(set.direct_y), groups, mlp,
                                     reports);
}

OperatorResult evaluate(const std::string& operator_name,
                        std::span<const dataset::Dataset* const> held_out,
                        const gesture::GestureMapping& gm, const gesture::DirectMapping& dm,
                        const gesture::Waypoints& waypoints) {
  OperatorResult r;
  r.operator_name = operator_name;
  const auto mapped = [&](const auto& mapping, const dataset::GloveRow& row,
                          const dataset::Dataset& d) {
    const auto res = mapping.map(row.angles);
    if (!res) {
      throw Error(d.dir + "/glove.csv:" + std::to_string(row.line) +
                  ": a mapping refused this labelled sample");
    }
    return res->motors;
  };
  for (const dataset::Dataset* d : held_out) {
    for (const dataset::Label& l : d->labels) {
      const auto rows = d->samples(l);
      switch (l.kind) {
        case dataset::Kind::kClassifier:
          for (const dataset::GloveRow& row : rows) {
            const int predicted = static_cast<int>(gm.classify(row.angles));
            r.confusion.add(l.gesture, predicted);
            r.accuracy.add(dataset::position_in_motion(rows, row), predicted == l.gesture);
          }
          break;
        case dataset::Kind::kProgress: {
          const auto g = static_cast<gesture::Gesture>(l.gesture);
          const gesture::Motors target = gesture::playback(waypoints, g, l.level);
          const auto level = static_cast<std::size_t>(std::lround(l.level * 5.0));
          for (const dataset::GloveRow& row : rows) {
            const double e = std::abs(gm.progress(g, row.angles) - l.level);
            r.progress_error[static_cast<std::size_t>(l.gesture - 1)].add(e);
            r.progress_error_by_level[level].add(e);
            r.holds_gesture.add(rms_error(mapped(gm, row, *d), target));
            r.holds_direct.add(rms_error(mapped(dm, row, *d), target));
          }
          break;
        }
        case dataset::Kind::kDirect: {
          const gesture::Motors target = motors_of(l.motors);
          for (const dataset::GloveRow& row : rows) {
            r.pairs_gesture.add(rms_error(mapped(gm, row, *d), target));
            r.pairs_direct.add(rms_error(mapped(dm, row, *d), target));
          }
          break;
        }
      }
    }
  }
  return r;
}

std::vector<OperatorResult> leave_one_operator_out_evaluation(
    std::span<const dataset::Dataset> sets, const Trainer& train,
    const gesture::Waypoints& waypoints, const std::vector<gesture::FingerGroup>& groups) {
  const std::vector<std::string> names = operators_of(sets);
  std::vector<OperatorResult> results;
  for (const Fold& fold : leave_one_operator_out(names)) {
    Models models = train(fold, training_set(sets, fold.train));
    const gesture::GestureMapping gm(std::move(models.gesture), waypoints);
    const gesture::DirectMapping dm(std::move(models.direct), groups);
    std::vector<const dataset::Dataset*> test;
    for (const std::size_t i : fold.test) test.push_back(&sets[i]);
    results.push_back(evaluate(fold.held_out, test, gm, dm, waypoints));
  }
  return results;
}

std::vector<Fold> train_on_one(std::span<const std::string> operators,
                               const std::string& train_operator) {
  std::vector<std::size_t> train;
  for (std::size_t i = 0; i < operators.size(); ++i)
    if (operators[i] == train_operator) train.push_back(i);
  if (train.empty()) {
    std::string known;
    for (const std::string& o : operators) {
      if (known.find("'" + o + "'") == std::string::npos) known += (known.empty() ? "'" : ", '") + o + "'";
    }
    throw Error("--train '" + train_operator + "': no data set of that operator (operators: " + known + ")");
  }
  std::vector<Fold> folds;
  for (std::size_t i = 0; i < operators.size(); ++i) {
    if (operators[i] == train_operator) continue;
    auto it = std::find_if(folds.begin(), folds.end(), [&](const Fold& f) { return f.held_out == operators[i]; });
    if (it == folds.end()) {
      folds.push_back({operators[i], {}, train});
      it = folds.end() - 1;
    }
    it->test.push_back(i);
  }
  if (folds.empty()) {
    throw Error("--train '" + train_operator + "': every data set is that operator's; at least one other operator is needed");
  }
  return folds;
}

std::vector<OperatorResult> train_on_one_evaluation(
    std::span<const dataset::Dataset> sets, const std::string& train_operator, const Trainer& train,
    const gesture::Waypoints& waypoints, const std::vector<gesture::FingerGroup>& groups) {
  const std::vector<std::string> names = operators_of(sets);
  const std::vector<Fold> folds = train_on_one(names, train_operator);
  Models models = train(folds.front(), training_set(sets, folds.front().train));
  const gesture::GestureMapping gm(std::move(models.gesture), waypoints);
  const gesture::DirectMapping dm(std::move(models.direct), groups);
  std::vector<OperatorResult> results;
  for (const Fold& fold : folds) {
    std::vector<const dataset::Dataset*> test;
    for (const std::size_t i : fold.test) test.push_back(&sets[i]);
    results.push_back(evaluate(fold.held_out, test, gm, dm, waypoints));
  }
  return results;
}

LossHistoryStats loss_history_stats(const std::vector<double>& h, double tolerance) {
  LossHistoryStats st;
  std::vector<double> d;
  int run = 0;
  for (std::size_t e = 1; e < h.size(); ++e) {
    d.push_back(std::abs(h[e] - h[e - 1]));
    if (d.back() < tolerance) {
      ++st.below;
      st.longest_run = std::max(st.longest_run, ++run);
    } else {
      run = 0;
    }
  }
  if (d.empty()) {
    st.median_abs_change = st.min_abs_change = std::numeric_limits<double>::quiet_NaN();
    return st;
  }
  std::sort(d.begin(), d.end());
  st.min_abs_change = d.front();
  st.median_abs_change = d.size() % 2 ? d[d.size() / 2] : 0.5 * (d[d.size() / 2 - 1] + d[d.size() / 2]);
  return st;
}

StopRuleStudy stop_rule_study(const learning::MlpConfig& mlp,
                              const std::vector<gesture::FingerGroup>& groups, int seed,
                              int pairs) {
  synthetic::GestureOperatorConfig c;
  c.seed = training_operator_seed(42, 3);
  c.hand = synthetic::kExpertHand;
  synthetic::GestureOperator expert(c);
  const synthetic::DirectDataSet train = synthetic::direct_data(expert, pairs);
  synthetic::GestureOperatorConfig tc;
  tc.seed = tester_seed(seed, 2, 0);
  tc.hand = synthetic::kMappingTesters[0];
  synthetic::GestureOperator tester(tc);
  const synthetic::DirectDataSet held = synthetic::direct_data(tester, pairs);

  StopRuleStudy st;
  st.pairs = train.x.size();
  const auto score = [&](learning::StopRule rule, std::vector<learning::MlpTrainReport>* reports) {
    learning::MlpConfig m = mlp;
    m.stop_rule = rule;
    gesture::DirectModel model =
        gesture::train_direct_model(matrix(train.x), matrix(train.y), groups, m, reports);
    if (st.networks.empty()) {
      for (const auto& g : model.groups) st.networks.push_back(g.name);
    }
    const gesture::DirectMapping dm(std::move(model), groups);
    Mean e;
    for (std::size_t i = 0; i < held.x.size(); ++i) {
      const auto r = dm.map(held.x[i]);
      if (!r) throw Error("stop rule study: a SIMULATED sample was refused");
      gesture::Motors t{};
      std::copy(held.y[i].begin(), held.y[i].end(), t.begin());
      e.add(rms_error(r->motors, t));
    }
    return e.value();
  };
  st.held_out_change = score(learning::StopRule::kChange, &st.change);
  st.held_out_no_improvement = score(learning::StopRule::kNoImprovement, &st.no_improvement);
  return st;
}

std::uint64_t training_operator_seed(int seed, int k) {
  return static_cast<std::uint64_t>(seed) * 1000 + static_cast<std::uint64_t>(k);
}

std::uint64_t tester_seed(int seed, int experiment, std::size_t tester) {
  return static_cast<std::uint64_t>(seed) * 1000 + static_cast<std::uint64_t>(experiment * 100) +
         tester;
}

gesture::Motors synthetic_target(int gesture, double p) {
  const synthetic::GloveAngles pose = synthetic::nominal_pose(gesture, p);
  const synthetic::MotorCommands m = synthetic::mirrored_motors(pose);
  gesture::Motors out{};
  std::copy(m.begin(), m.end(), out.begin());
  return out;
}

}  // namespace teleop::evaluation
