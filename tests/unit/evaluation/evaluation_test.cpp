// The evaluation maths: a confusion matrix and progress bins counted by hand, the RMS error,
// leave-one-operator-out folds, and that a held-out operator's data never reaches training.

#include "teleop/evaluation/evaluation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "teleop/core/error.hpp"
#include "teleop/dataset/simulated.hpp"

namespace teleop::evaluation {
namespace {

TEST(ConfusionMatrix, CountsTruthInRowsAndPredictionsInColumns) {
  ConfusionMatrix c;
  const std::vector<std::pair<int, int>> samples{{1, 1}, {1, 1}, {1, 1}, {1, 2}, {2, 2},
                                                 {2, 2}, {3, 1}, {3, 3}, {3, 3}};
  for (const auto& [truth, predicted] : samples) c.add(truth, predicted);
  const std::array<std::array<std::uint64_t, 3>, 3> expected{{{3, 1, 0}, {0, 2, 0}, {1, 0, 2}}};
  EXPECT_EQ(c.counts, expected);
  EXPECT_EQ(c.total(), 9u);
  EXPECT_EQ(c.right(), 7u);
  EXPECT_DOUBLE_EQ(c.accuracy_percent(), 700.0 / 9.0);
  ConfusionMatrix sum;
  sum += c;
  sum += c;
  EXPECT_EQ(sum.counts[2][0], 2u);
  EXPECT_TRUE(std::isnan(ConfusionMatrix{}.accuracy_percent()));
}

TEST(ProgressBins, PutsProgressInBinsOfTenPercentWithOneInTheLast) {
  EXPECT_EQ(ProgressBins::bin_of(0.0), 0);
  EXPECT_EQ(ProgressBins::bin_of(0.0999), 0);
  EXPECT_EQ(ProgressBins::bin_of(0.1), 1);
  EXPECT_EQ(ProgressBins::bin_of(0.95), 9);
  EXPECT_EQ(ProgressBins::bin_of(1.0), 9);
  ProgressBins b;
  b.add(0.05, true);
  b.add(0.02, false);
  b.add(0.03, false);
  b.add(0.04, true);
  b.add(1.0, true);
  EXPECT_DOUBLE_EQ(b.percent(0), 50.0);
  EXPECT_DOUBLE_EQ(b.percent(9), 100.0);
  EXPECT_TRUE(std::isnan(b.percent(5)));
}

TEST(RmsError, IsTheRootMeanSquareOverTheTwelveMotors) {
  gesture::Motors a{}, b{};
  b.fill(0.5);
  EXPECT_DOUBLE_EQ(rms_error(a, b), 0.5);
  b.fill(0.0);
  b[0] = 1.2;
  EXPECT_DOUBLE_EQ(rms_error(a, b), std::sqrt(1.44 / 12.0));
  Mean m;
  EXPECT_TRUE(std::isnan(m.value()));
  m.add(1.0);
  m.add(2.0);
  EXPECT_DOUBLE_EQ(m.value(), 1.5);
}

TEST(LeaveOneOperatorOut, HoldsOutEachOperatorsDataSetsAndTrainsOnAllOthers) {
  const std::vector<std::string> ops{"a", "b", "a", "c"};
  const auto folds = leave_one_operator_out(ops);
  ASSERT_EQ(folds.size(), 3u);
  EXPECT_EQ(folds[0].held_out, "a");
  EXPECT_EQ(folds[0].test, (std::vector<std::size_t>{0, 2}));
  EXPECT_EQ(folds[0].train, (std::vector<std::size_t>{1, 3}));
  EXPECT_EQ(folds[1].held_out, "b");
  EXPECT_EQ(folds[1].test, (std::vector<std::size_t>{1}));
  EXPECT_EQ(folds[1].train, (std::vector<std::size_t>{0, 2, 3}));
  EXPECT_EQ(folds[2].held_out, "c");
  EXPECT_EQ(folds[2].train, (std::vector<std::size_t>{0, 1, 2}));
}

TEST(LeaveOneOperatorOut, NeedsAtLeastTwoOperators) {
  const std::vector<std::string> one{"alice", "alice"};
  try {
    (void)leave_one_operator_out(one);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(),
                 "leave-one-operator-out needs data sets of at least 2 operators, got 1 "
                 "('alice')");
  }
  EXPECT_THROW((void)leave_one_operator_out(std::vector<std::string>{}), Error);
}

dataset::Dataset small(std::uint64_t seed, const std::string& name) {
  dataset::SimulatedProtocol p;
  p.classifier_repetitions = 2;
  p.classifier_samples = 12;
  p.progress_repetitions = 1;
  p.direct_pairs = 4;
  p.hold_samples = 2;
  p.rest_samples = 1;
  synthetic::GestureOperatorConfig op;
  op.seed = seed;
  dataset::Dataset d = dataset::simulate_dataset(op, p, 1'800'000'000'000'000'000LL);
  d.info.operator_name = name;
  return d;
}

TEST(LeaveOneOperatorOut, TheHeldOutOperatorsDataNeverReachesTraining) {
  // Four data sets of three operators; "ann" has two.
  const std::vector<dataset::Dataset> sets{small(1, "ann"), small(2, "bob"), small(3, "ann"),
                                           small(4, "cy")};
  const auto angles_of = [](const dataset::Dataset& d) {
    std::set<dataset::Angles> s;
    for (const auto& r : d.glove) s.insert(r.angles);
    dataset::TrainingSet t;
    t.append(d);
    for (const auto& x : t.progress_x) s.insert(x);  // the holds' means
    for (const auto& x : t.direct_x) s.insert(x);
    return s;
  };
  std::vector<std::string> trained_folds;
  learning::MlpConfig mlp;
  mlp.max_epochs = 2;
  const Trainer trainer = [&](const Fold& fold, const dataset::TrainingSet& set) {
    trained_folds.push_back(fold.held_out);
    std::set<dataset::Angles> held_out, others;
    for (std::size_t i = 0; i < sets.size(); ++i) {
      const auto a = angles_of(sets[i]);
      (sets[i].info.operator_name == fold.held_out ? held_out : others).insert(a.begin(), a.end());
    }
    std::size_t expected_classifier = 0;
    for (std::size_t i = 0; i < sets.size(); ++i) {
      if (sets[i].info.operator_name == fold.held_out) continue;
      dataset::TrainingSet t;
      t.append(sets[i]);
      expected_classifier += t.classifier_x.size();
    }
    EXPECT_EQ(set.classifier_x.size(), expected_classifier) << fold.held_out;
    for (const auto* xs : {&set.classifier_x, &set.progress_x, &set.direct_x}) {
      for (const auto& x : *xs) {
        EXPECT_EQ(held_out.count(x), 0u)
            << "fold " << fold.held_out << ": a held-out sample trained";
        EXPECT_EQ(others.count(x), 1u) << "fold " << fold.held_out;
      }
    }
    Models m;
    m.gesture = train_gesture(set);
    m.direct = train_direct(set, gesture::default_finger_groups(), mlp);
    return m;
  };
  const auto results = leave_one_operator_out_evaluation(
      sets, trainer, gesture::default_adapt_waypoints(), gesture::default_finger_groups());
  EXPECT_EQ(trained_folds, (std::vector<std::string>{"ann", "bob", "cy"}));
  ASSERT_EQ(results.size(), 3u);
  EXPECT_EQ(results[0].operator_name, "ann");
  // Each held-out operator is evaluated on all of its own samples and no other's.
  EXPECT_EQ(results[0].confusion.total(), 2u * 36u);
  EXPECT_EQ(results[1].confusion.total(), 36u);
  EXPECT_EQ(results[0].holds_gesture.n, 2u * 18u * 2u);
  EXPECT_EQ(results[2].pairs_direct.n, 4u * 2u);
  EXPECT_EQ(results[2].progress_error_by_level[5].n, 3u * 2u);
}

TEST(Evaluate, ComparesTheGestureMappingWithTheDesignedCommandOfTheLabel) {
  // Evaluated on a data set it was trained on, the gesture mapping comes close to the
  // designed command on the holds, and is far from the direct pairs' arbitrary poses.
  const std::vector<dataset::Dataset> sets{small(1, "ann"), small(2, "bob")};
  dataset::TrainingSet set = training_set(sets, std::vector<std::size_t>{0, 1});
  learning::MlpConfig mlp;
  mlp.max_epochs = 2;
  const gesture::GestureMapping gm(train_gesture(set), gesture::default_adapt_waypoints());
  const gesture::DirectMapping dm(train_direct(set, gesture::default_finger_groups(), mlp),
                                  gesture::default_finger_groups());
  std::vector<const dataset::Dataset*> test{&sets[1]};
  const OperatorResult r = evaluate("bob", test, gm, dm, gesture::default_adapt_waypoints());
  EXPECT_EQ(r.confusion.total(), 36u);
  // The samples are in the training set here, so the classifier is nearly always right.
  EXPECT_GT(r.confusion.accuracy_percent(), 80.0);
  EXPECT_LT(r.holds_gesture.value(), 0.1);
  EXPECT_GT(r.pairs_gesture.value(), r.holds_gesture.value());
}

TEST(SyntheticTarget, IsTheMixersCommandOfTheNominalGesture) {
  const gesture::Motors open = synthetic_target(1, 0.0);
  const gesture::Motors closed = synthetic_target(1, 1.0);
  EXPECT_LT(open[3], closed[3]);  // index MCP closes
  // The shipped waypoints were made from these poses, to 3 decimals.
  const auto& w = gesture::default_adapt_waypoints();
  for (std::size_t m = 0; m < gesture::kMotors; ++m) {
    EXPECT_NEAR(w[1][5][m], synthetic_target(2, 1.0)[m], 6e-4) << m;
  }
}

TEST(SyntheticSeeds, NoTesterIsATrainingOperatorWhateverTheSeeds) {
  std::set<std::uint64_t> training;
  for (int seed = 0; seed <= 2000; ++seed) {
    for (int k = 1; k <= 3; ++k) training.insert(training_operator_seed(seed, k));
  }
  EXPECT_EQ(training_operator_seed(42, 1), 42001u);  // what made config/models
  for (int seed = 0; seed <= 2000; ++seed) {
    for (int experiment = 1; experiment <= 2; ++experiment) {
      for (std::size_t t = 0; t < 5; ++t) {
        EXPECT_EQ(training.count(tester_seed(seed, experiment, t)), 0u) << seed;
      }
    }
  }
}

TEST(ConfusionMatrixDeathTest, AClassOutsideOneToThreeAbortsNamingFileAndLine) {
  ConfusionMatrix c;
  EXPECT_DEATH(c.add(0, 1), "confusion\\.hpp:[0-9]+: .*ids 1\\.\\.3 given truth 0, predicted 1");
  EXPECT_DEATH(c.add(2, 4), "confusion\\.hpp:[0-9]+: .*ids 1\\.\\.3 given truth 2, predicted 4");
}

}  // namespace
}  // namespace teleop::evaluation
