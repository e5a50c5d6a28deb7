#include "teleop/mapping/fuzzy.hpp"

#include <algorithm>
#include <cmath>

namespace teleop::mapping {
namespace {

constexpr std::array<std::string_view, kGraspTypeCount + 1> kGraspNames{
    "none", "TIe", "TIf", "TIMe", "TIMf", "TIMRe", "TIMRf", "tripod", "sphere", "disk"};

constexpr std::array<std::string_view, kFuzzyVariableCount> kVariableNames{
    "thumb_roll",   "thumb_flexion",          "index_flexion",        "middle_flexion",
    "ring_flexion", "index_middle_abduction", "middle_ring_abduction"};

double flexion_variable(double distal, double medium, double proximal, const FlexionWeights& w,
                        double gain) {
  return saturate(w.a1 * distal + w.a2 * medium + w.a3 * std::exp(-gain * (1.0 - proximal)));
}

/// A rule from Fig. 14's row text, e.g. "BAACC--".
FuzzyRule rule(std::string_view row, GraspType then) {
  FuzzyRule r;
  for (std::size_t i = 0; i < kFuzzyVariableCount; ++i) r.when[i] = static_cast<Term>(row[i]);
  r.then = then;
  return r;
}

}  // namespace

std::string_view grasp_name(GraspType g) {
  const auto i = static_cast<std::size_t>(gt_of(g));
  return i < kGraspNames.size() ? kGraspNames[i] : std::string_view("invalid");
}

std::optional<GraspType> grasp_from_name(std::string_view name) {
  for (std::size_t i = 0; i < kGraspNames.size(); ++i) {
    if (kGraspNames[i] == name) return static_cast<GraspType>(i);
  }
  return std::nullopt;
}

std::string_view fuzzy_variable_name(std::size_t variable) {
  return variable < kVariableNames.size() ? kVariableNames[variable] : std::string_view("?");
}

double falling_edge(double x, const Edge& e) {
  if (x <= e.a) return 1.0;
  if (x >= e.b) return 0.0;
  const double w = e.b - e.a;
  if (x <= 0.5 * (e.a + e.b)) {
    const double u = (x - e.a) / w;
    return 1.0 - 2.0 * u * u;
  }
  const double u = (e.b - x) / w;
  return 2.0 * u * u;
}

double rising_edge(double x, const Edge& e) { return 1.0 - falling_edge(x, e); }

Memberships memberships(double x, const VariableSets& s) {
  Memberships m;
  m.a = falling_edge(x, s.a_falls);
  m.b = rising_edge(x, s.b_rises);
  if (s.b_falls) m.b = std::min(m.b, falling_edge(x, *s.b_falls));
  if (s.c_rises) m.c = rising_edge(x, *s.c_rises);
  return m;
}

std::array<VariableSets, kFuzzyVariableCount> FuzzyConfig::default_sets() {
  const VariableSets abduction{{0.50, 0.60}, {0.40, 0.60}, Edge{0.75, 0.95}, Edge{0.70, 0.80}};
  return {VariableSets{{0.20, 0.30}, {0.15, 0.30}, std::nullopt, std::nullopt},  // V_R^T
          VariableSets{{0.30, 0.40}, {0.30, 0.40}, Edge{0.70, 0.80}, Edge{0.70, 0.80}},
          VariableSets{{0.22, 0.35}, {0.22, 0.35}, Edge{0.55, 0.65}, Edge{0.55, 0.65}},
          VariableSets{{0.25, 0.35}, {0.25, 0.35}, Edge{0.70, 0.75}, Edge{0.70, 0.75}},
          VariableSets{{0.26, 0.35}, {0.26, 0.35}, Edge{0.75, 0.83}, Edge{0.75, 0.83}},
          abduction,
          abduction};
}

std::vector<FuzzyRule> FuzzyConfig::default_rules() {
  // Fig. 14; columns V_R^T, V_F^T, V_F^I, V_F^M, V_F^R, V_A^IM, V_A^MR.
  return {rule("BAACC--", GraspType::kTIe),     // 1
          rule("BBBCC--", GraspType::kTIf),     // 2
          rule("BAAACC-", GraspType::kTIMe),    // 3
          rule("BBBBCB-", GraspType::kTIMf),    // 4
          rule("BAAAACC", GraspType::kTIMRe),   // 5
          rule("BBBBBBB", GraspType::kTIMRf),   // 6
          rule("BBBBBCC", GraspType::kTIMRf),   // 7
          rule("BAAACA-", GraspType::kTripod),  // 8
          rule("BAAACB-", GraspType::kTripod),  // 9
          rule("BBBBBAA", GraspType::kSphere),  // 10
          rule("BAAAAAA", GraspType::kDisk),    // 11
          rule("BAAAABB", GraspType::kDisk)};   // 12
}

FuzzyInputs fuzzy_inputs(const NormalisedGlove& g, const FuzzyConfig& c) {
  const double k = c.proximal_gain;
  FuzzyInputs v{};
  v[kThumbRoll] = g.thumb_base;
  v[kThumbFlexion] =
      flexion_variable(g.thumb_distal, g.thumb_medium, g.thumb_index_abduction, c.weights[0], k);
  v[kIndexFlexion] =
      flexion_variable(g.index_distal, g.index_medium, g.index_proximal, c.weights[1], k);
  v[kMiddleFlexion] =
      flexion_variable(g.middle_distal, g.middle_medium, g.middle_proximal, c.weights[2], k);
  v[kRingFlexion] =
      flexion_variable(g.ring_distal, g.ring_medium, g.ring_proximal, c.weights[3], k);
  v[kIndexMiddleSpread] = g.index_middle_abduction;
  v[kMiddleRingSpread] = g.middle_ring_abduction;
  return v;
}

Alpha fuzzy_alpha(const FuzzyInputs& v, const FuzzyConfig& c) {
  std::array<Memberships, kFuzzyVariableCount> m;
  for (std::size_t i = 0; i < kFuzzyVariableCount; ++i) m[i] = memberships(v[i], c.sets[i]);
  Alpha alpha{};
  for (const FuzzyRule& r : c.rules) {
    if (r.then == GraspType::kNone) continue;
    double strength = 1.0;
    for (std::size_t i = 0; i < kFuzzyVariableCount; ++i) {
      switch (r.when[i]) {
        case Term::kAny:
          break;
        case Term::kA:
          strength = std::min(strength, m[i].a);
          break;
        case Term::kB:
          strength = std::min(strength, m[i].b);
          break;
        case Term::kC:
          strength = std::min(strength, m[i].c);
          break;
      }
    }
    double& a = alpha[alpha_index(r.then)];
    a = std::max(a, strength);
  }
  return alpha;
}

GraspType grasp_type(const Alpha& alpha, double tau) {
  // max_element returns the first of equal maxima: ties go to the lower index.
  const auto best = std::max_element(alpha.begin(), alpha.end());
  if (*best < tau) return GraspType::kNone;
  return grasp_at(static_cast<std::size_t>(best - alpha.begin()));
}

Recognition recognise(const NormalisedGlove& g, const FuzzyConfig& c) {
  Recognition r;
  r.inputs = fuzzy_inputs(g, c);
  r.alpha = fuzzy_alpha(r.inputs, c);
  r.gt = grasp_type(r.alpha, c.tau);
  return r;
}

}  // namespace teleop::mapping
