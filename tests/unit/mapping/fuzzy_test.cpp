// Paper 1's fuzzy grasp recognition (Section IV-B) as docs/mapping.md reads it.
// Expected values are computed by hand from Eq. 4, Eq. 7, Fig. 14 and the pinned GT rule.

#include "teleop/mapping/fuzzy.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstddef>
#include <random>
#include <string>

namespace teleop::mapping {
namespace {

constexpr double kEps = 1e-12;

// --- Eq. 7 --------------------------------------------------------------------------------

TEST(FallingEdge, IsOneUpToAAndZeroFromB) {
  const Edge e{0.2, 0.6};
  EXPECT_EQ(falling_edge(-1.0, e), 1.0);
  EXPECT_EQ(falling_edge(0.2, e), 1.0);
  EXPECT_EQ(falling_edge(0.6, e), 0.0);
  EXPECT_EQ(falling_edge(2.0, e), 0.0);
}

TEST(FallingEdge, IsOneHalfAtTheMidpointAndQuadraticOnEitherSide) {
  const Edge e{0.2, 0.6};
  EXPECT_NEAR(falling_edge(0.4, e), 0.5, kEps);
  // A quarter of the way: 1 - 2 (1/4)^2 = 0.875; three quarters: 2 (1/4)^2 = 0.125.
  EXPECT_NEAR(falling_edge(0.3, e), 0.875, kEps);
  EXPECT_NEAR(falling_edge(0.5, e), 0.125, kEps);
}

TEST(RisingEdge, IsOneMinusTheFallingEdge) {
  const Edge e{0.22, 0.35};
  EXPECT_EQ(rising_edge(0.22, e), 0.0);
  EXPECT_EQ(rising_edge(0.35, e), 1.0);
  EXPECT_NEAR(rising_edge(0.285, e), 0.5, kEps);
}

TEST(FallingEdge, IsMonotoneAndWithinTheUnitInterval) {
  int seed{42};
  std::mt19937 rng(static_cast<unsigned>(seed));
  std::uniform_real_distribution<double> u(-0.5, 1.5);
  for (int n = 0; n < 1000; ++n) {
    double a = u(rng);
    double b = u(rng);
    if (a == b) continue;
    if (a > b) std::swap(a, b);
    const Edge e{a, b};
    double x1 = u(rng);
    double x2 = u(rng);
    if (x1 > x2) std::swap(x1, x2);
    const double f1 = falling_edge(x1, e);
    const double f2 = falling_edge(x2, e);
    ASSERT_GE(f1, 0.0);
    ASSERT_LE(f1, 1.0);
    ASSERT_GE(f1, f2) << "x1 " << x1 << " x2 " << x2 << " edge " << a << ".." << b;
  }
}

TEST(Memberships, ThumbRollHasOnlyAAndBWithBARisingEdgeAlone) {
  const FuzzyConfig config;
  const VariableSets& s = config.sets[kThumbRoll];
  // A falls 0.20-0.30, B rises 0.15-0.30 (Fig. 20 as pinned).
  const Memberships at_mid = memberships(0.25, s);
  EXPECT_NEAR(at_mid.a, 0.5, kEps);
  EXPECT_NEAR(at_mid.b, 1.0 - 2.0 * (0.05 / 0.15) * (0.05 / 0.15), kEps);  // 7/9
  EXPECT_EQ(at_mid.c, 0.0);
  const Memberships high = memberships(1.0, s);  // no falling edge: B stays 1
  EXPECT_EQ(high.a, 0.0);
  EXPECT_EQ(high.b, 1.0);
  EXPECT_EQ(high.c, 0.0);
}

TEST(Memberships, BIsTheMinimumOfItsRisingAndFallingEdges) {
  const FuzzyConfig config;
  const VariableSets& s = config.sets[kIndexFlexion];  // 0.22-0.35, 0.55-0.65
  const Memberships core = memberships(0.45, s);
  EXPECT_EQ(core.a, 0.0);
  EXPECT_EQ(core.b, 1.0);
  EXPECT_EQ(core.c, 0.0);
  const Memberships upper = memberships(0.60, s);  // midpoint of B's falling and C's rising
  EXPECT_NEAR(upper.b, 0.5, kEps);
  EXPECT_NEAR(upper.c, 0.5, kEps);
  const Memberships lower = memberships(0.285, s);  // midpoint of A's falling and B's rising
  EXPECT_NEAR(lower.a, 0.5, kEps);
  EXPECT_NEAR(lower.b, 0.5, kEps);
}

TEST(Memberships, AbductionSetsOverlapAsFig20IsRead) {
  const FuzzyConfig config;
  const VariableSets& s = config.sets[kIndexMiddleSpread];
  // A falls 0.50-0.60, B rises 0.40-0.60 and falls 0.75-0.95, C rises 0.70-0.80.
  const Memberships m = memberships(0.5, s);
  EXPECT_EQ(m.a, 1.0);
  EXPECT_NEAR(m.b, 0.5, kEps);
  const Memberships n = memberships(0.77, s);
  EXPECT_NEAR(n.b, 1.0 - 2.0 * 0.1 * 0.1, kEps);  // 0.98
  EXPECT_NEAR(n.c, 1.0 - 2.0 * 0.3 * 0.3, kEps);  // 0.82
}

// --- Eq. 2-4 -------------------------------------------------------------------------------

NormalisedGlove glove_at(double v) {
  NormalisedGlove g{};
  g.thumb_base = g.thumb_index_abduction = g.thumb_medium = g.thumb_distal = v;
  g.index_proximal = g.index_medium = g.index_distal = g.index_middle_abduction = v;
  g.middle_proximal = g.middle_medium = g.middle_distal = g.middle_ring_abduction = v;
  g.ring_proximal = g.ring_medium = g.ring_distal = v;
  return g;
}

TEST(FuzzyInputs, WeighDistalMediumAndProximalAsTableI) {
  NormalisedGlove g = glove_at(0.0);
  g.thumb_base = 0.3;
  g.thumb_distal = 0.4;
  g.thumb_medium = 0.6;
  g.thumb_index_abduction = 1.0;  // a3 = 0 for the thumb: no contribution
  g.index_distal = 0.5;
  g.index_medium = 0.5;
  g.index_proximal = 0.9;
  g.middle_distal = 0.2;
  g.middle_medium = 0.4;
  g.middle_proximal = 1.0;
  g.ring_distal = 0.0;
  g.ring_medium = 0.0;
  g.ring_proximal = 0.5;
  g.index_middle_abduction = 0.25;
  g.middle_ring_abduction = 0.75;
  const FuzzyInputs v = fuzzy_inputs(g, FuzzyConfig{});
  EXPECT_NEAR(v[kThumbRoll], 0.3, kEps);
  EXPECT_NEAR(v[kThumbFlexion], 0.7 * 0.4 + 0.3 * 0.6, kEps);
  EXPECT_NEAR(v[kIndexFlexion], 0.3 * 0.5 + 0.6 * 0.5 + std::exp(-2.0), kEps);
  EXPECT_NEAR(v[kMiddleFlexion], 0.25 * 0.2 + 0.75 * 0.4 + 0.3, kEps);
  EXPECT_NEAR(v[kRingFlexion], std::exp(-10.0), kEps);
  EXPECT_NEAR(v[kIndexMiddleSpread], 0.25, kEps);
  EXPECT_NEAR(v[kMiddleRingSpread], 0.75, kEps);
}

TEST(FuzzyInputs, SaturateAFullyFlexedFingerToOne) {
  const FuzzyInputs v = fuzzy_inputs(glove_at(1.0), FuzzyConfig{});
  EXPECT_EQ(v[kIndexFlexion], 1.0);  // 0.3 + 0.6 + 1 = 1.9 before Sat
  EXPECT_EQ(v[kRingFlexion], 1.0);
  EXPECT_NEAR(v[kThumbFlexion], 1.0, kEps);
}

// --- Fig. 14 -------------------------------------------------------------------------------

/// A value with membership 1 in `set` and 0 in the variable's other sets (default edges).
double crisp(std::size_t variable, char set) {
  // Per variable: the value for A, B, C.
  static constexpr std::array<std::array<double, 3>, kFuzzyVariableCount> kValues{{
      {0.10, 0.50, -1.0},  // V_R^T (no C)
      {0.20, 0.55, 0.90},  // V_F^T
      {0.10, 0.45, 0.80},  // V_F^I
      {0.10, 0.50, 0.90},  // V_F^M
      {0.10, 0.55, 0.95},  // V_F^R
      {0.30, 0.68, 0.97},  // V_A^IM
      {0.30, 0.68, 0.97},  // V_A^MR
  }};
  return kValues[variable][static_cast<std::size_t>(set - 'A')];
}

FuzzyInputs inputs_for(const std::string& row, char any_as) {
  FuzzyInputs v{};
  for (std::size_t i = 0; i < kFuzzyVariableCount; ++i) {
    const char set = row[i] == '-' ? any_as : row[i];
    v[i] = crisp(i, set);
  }
  return v;
}

TEST(CrispValues, BelongToExactlyOneSet) {
  const FuzzyConfig c;
  for (std::size_t i = 0; i < kFuzzyVariableCount; ++i) {
    for (char set : {'A', 'B', 'C'}) {
      if (i == kThumbRoll && set == 'C') continue;
      const Memberships m = memberships(crisp(i, set), c.sets[i]);
      EXPECT_EQ(m.a, set == 'A' ? 1.0 : 0.0) << fuzzy_variable_name(i) << " " << set;
      EXPECT_EQ(m.b, set == 'B' ? 1.0 : 0.0) << fuzzy_variable_name(i) << " " << set;
      EXPECT_EQ(m.c, set == 'C' ? 1.0 : 0.0) << fuzzy_variable_name(i) << " " << set;
    }
  }
}

struct RuleCase {
  int number;
  std::string row;  // Fig. 14, columns V_R^T V_F^T V_F^I V_F^M V_F^R V_A^IM V_A^MR
  GraspType grasp;
};

class EachRuleOfFig14 : public ::testing::TestWithParam<RuleCase> {};

TEST_P(EachRuleOfFig14, FiresFullyOnItsCrispInputWhateverTheAnyColumnsHold) {
  const RuleCase& r = GetParam();
  const FuzzyConfig c;
  for (char any_as : {'A', 'B', 'C'}) {
    const Alpha alpha = fuzzy_alpha(inputs_for(r.row, any_as), c);
    EXPECT_EQ(alpha[alpha_index(r.grasp)], 1.0) << "rule " << r.number << ", - as " << any_as;
    EXPECT_EQ(grasp_type(alpha, c.tau), r.grasp) << "rule " << r.number << ", - as " << any_as;
    for (std::size_t g = 0; g < kGraspTypeCount; ++g) {
      if (grasp_at(g) != r.grasp) {
        EXPECT_EQ(alpha[g], 0.0) << "rule " << r.number << " also fires "
                                 << grasp_name(grasp_at(g));
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    Fig14, EachRuleOfFig14,
    ::testing::Values(
        RuleCase{1, "BAACC--", GraspType::kTIe}, RuleCase{2, "BBBCC--", GraspType::kTIf},
        RuleCase{3, "BAAACC-", GraspType::kTIMe}, RuleCase{4, "BBBBCB-", GraspType::kTIMf},
        RuleCase{5, "BAAAACC", GraspType::kTIMRe}, RuleCase{6, "BBBBBBB", GraspType::kTIMRf},
        RuleCase{7, "BBBBBCC", GraspType::kTIMRf}, RuleCase{8, "BAAACA-", GraspType::kTripod},
        RuleCase{9, "BAAACB-", GraspType::kTripod}, RuleCase{10, "BBBBBAA", GraspType::kSphere},
        RuleCase{11, "BAAAAAA", GraspType::kDisk}, RuleCase{12, "BAAAABB", GraspType::kDisk}),
    [](const ::testing::TestParamInfo<RuleCase>& param_info) {
      return "Rule" + std::to_string(param_info.param.number);
    });

TEST(FuzzyAlpha, TakesTheMinimumOfTheAntecedents) {
  // Rule 1 with V_R^T at 0.25 (B = 7/9) and V_F^I at 0.285 (A = 0.5): min = 0.5.
  FuzzyInputs v = inputs_for("BAACC--", 'A');
  v[kThumbRoll] = 0.25;
  EXPECT_NEAR(fuzzy_alpha(v, FuzzyConfig{})[alpha_index(GraspType::kTIe)], 7.0 / 9.0, kEps);
  v[kIndexFlexion] = 0.285;
  EXPECT_NEAR(fuzzy_alpha(v, FuzzyConfig{})[alpha_index(GraspType::kTIe)], 0.5, kEps);
}

TEST(FuzzyAlpha, AggregatesRulesOfTheSameGraspWithTheMaximum) {
  // TIMRf: rule 6 (abductions B) and rule 7 (abductions C). At 0.77, B = 0.98 and C = 0.82.
  FuzzyInputs v = inputs_for("BBBBB--", 'A');
  v[kIndexMiddleSpread] = 0.77;
  v[kMiddleRingSpread] = 0.77;
  const Alpha alpha = fuzzy_alpha(v, FuzzyConfig{});
  EXPECT_NEAR(alpha[alpha_index(GraspType::kTIMRf)], 0.98, kEps);
  EXPECT_EQ(alpha[alpha_index(GraspType::kSphere)], 0.0);  // needs A: 0 at 0.77
}

TEST(FuzzyAlpha, IsZeroWhenTheThumbIsNotRolledAcrossThePalm) {
  // Every rule needs V_R^T in B, which is 0 up to 0.15.
  FuzzyInputs v = inputs_for("BAAAAAA", 'A');
  v[kThumbRoll] = 0.15;
  for (double a : fuzzy_alpha(v, FuzzyConfig{})) EXPECT_EQ(a, 0.0);
}

TEST(FuzzyAlpha, StaysWithinTheUnitIntervalForRandomInputs) {
  int seed{42};
  std::mt19937 rng(static_cast<unsigned>(seed));
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const FuzzyConfig c;
  for (int n = 0; n < 5000; ++n) {
    NormalisedGlove g{};
    for (double* p :
         {&g.thumb_base, &g.thumb_index_abduction, &g.thumb_medium, &g.thumb_distal,
          &g.index_proximal, &g.index_medium, &g.index_distal, &g.index_middle_abduction,
          &g.middle_proximal, &g.middle_medium, &g.middle_distal, &g.middle_ring_abduction,
          &g.ring_proximal, &g.ring_medium, &g.ring_distal}) {
      *p = u(rng);
    }
    const Recognition r = recognise(g, c);
    for (double v : r.inputs) ASSERT_TRUE(v >= 0.0 && v <= 1.0) << v;
    for (double a : r.alpha) ASSERT_TRUE(a >= 0.0 && a <= 1.0) << a;
  }
}

TEST(FuzzyAlpha, FollowsRulesGivenAsData) {
  FuzzyConfig c;
  c.rules = {
      FuzzyRule{{Term::kAny, Term::kAny, Term::kAny, Term::kAny, Term::kAny, Term::kAny, Term::kC},
                GraspType::kSphere}};
  FuzzyInputs v{};
  v[kMiddleRingSpread] = 0.97;
  const Alpha alpha = fuzzy_alpha(v, c);
  EXPECT_EQ(alpha[alpha_index(GraspType::kSphere)], 1.0);
  EXPECT_EQ(alpha[alpha_index(GraspType::kTIe)], 0.0);
}

// --- GT ------------------------------------------------------------------------------------

TEST(GraspTypeRule, IsNoneBelowTau) {
  Alpha alpha{};
  alpha[3] = 0.49;
  EXPECT_EQ(grasp_type(alpha, 0.5), GraspType::kNone);
}

TEST(GraspTypeRule, IsOnePlusTheArgmaxAtOrAboveTau) {
  Alpha alpha{};
  alpha[3] = 0.5;
  alpha[7] = 0.2;
  EXPECT_EQ(grasp_type(alpha, 0.5), GraspType::kTIMf);  // GT 4
  alpha[7] = 0.9;
  EXPECT_EQ(grasp_type(alpha, 0.5), GraspType::kSphere);  // GT 8
  EXPECT_EQ(gt_of(grasp_type(alpha, 0.5)), 8);
}

TEST(GraspTypeRule, GivesATieToTheLowerIndex) {
  Alpha alpha{};
  alpha[2] = 0.7;
  alpha[5] = 0.7;
  alpha[8] = 0.7;
  EXPECT_EQ(grasp_type(alpha, 0.5), GraspType::kTIMe);
}

TEST(GraspNames, RoundTripAndFollowEq6sOrder) {
  EXPECT_EQ(grasp_name(GraspType::kTIe), "TIe");
  EXPECT_EQ(grasp_name(GraspType::kDisk), "disk");
  EXPECT_EQ(gt_of(GraspType::kTripod), 7);
  for (int gt = 0; gt <= 9; ++gt) {
    const auto g = static_cast<GraspType>(gt);
    EXPECT_EQ(grasp_from_name(grasp_name(g)), g);
  }
  EXPECT_FALSE(grasp_from_name("pinch").has_value());
}

TEST(FuzzyConfigDefaults, AreTheTwelveRulesOfFig14) {
  const FuzzyConfig c;
  ASSERT_EQ(c.rules.size(), 12u);
  EXPECT_EQ(c.rules[6].then, GraspType::kTIMRf);
  EXPECT_EQ(c.rules[6].when[kIndexMiddleSpread], Term::kC);
  EXPECT_EQ(c.tau, 0.5);
  EXPECT_EQ(c.weights[0], (FlexionWeights{0.7, 0.3, 0.0}));
  EXPECT_EQ(c.weights[3], (FlexionWeights{0.15, 0.6, 1.0}));
  EXPECT_FALSE(c.sets[kThumbRoll].c_rises.has_value());
}

}  // namespace
}  // namespace teleop::mapping
