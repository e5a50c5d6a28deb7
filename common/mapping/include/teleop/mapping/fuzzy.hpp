#pragma once
// Paper 1's fuzzy grasp recognition (Section IV-B), as docs/mapping.md reads it.
// Every table (Table I's weights, Eq. 7's edges as Fig. 20 pins them, Fig. 14's rules, τ) is
// data in FuzzyConfig; the in-class defaults are the paper's values. Pure functions.

#include <array>
#include <cstddef>
#include <optional>
#include <string_view>
#include <vector>

#include "teleop/mapping/joint_space.hpp"

namespace teleop::mapping {

/// The nine grasp types of Section IV-A; the value is GT (Eq. 6's order), 0 is "none".
enum class GraspType : int {
  kNone = 0,
  kTIe,
  kTIf,
  kTIMe,
  kTIMf,
  kTIMRe,
  kTIMRf,
  kTripod,
  kSphere,
  kDisk,
};
constexpr std::size_t kGraspTypeCount = 9;

/// GT as an int (0 none, 1..9).
constexpr int gt_of(GraspType g) { return static_cast<int>(g); }
/// The grasp of index i of α (0..8).
constexpr GraspType grasp_at(std::size_t i) { return static_cast<GraspType>(i + 1); }
/// The index in α of a grasp other than kNone.
constexpr std::size_t alpha_index(GraspType g) { return static_cast<std::size_t>(gt_of(g) - 1); }
/// "none", "TIe", "TIf", "TIMe", "TIMf", "TIMRe", "TIMRf", "tripod", "sphere", "disk".
std::string_view grasp_name(GraspType g);
/// The grasp of a name grasp_name() gives (kNone for "none"); nullopt for anything else.
std::optional<GraspType> grasp_from_name(std::string_view name);

/// The seven FLC inputs, in Fig. 14's column order.
enum FuzzyVariable : std::size_t {
  kThumbRoll = 0,          // V_R^T = norm(S_B^T)
  kThumbFlexion = 1,       // V_F^T
  kIndexFlexion = 2,       // V_F^I
  kMiddleFlexion = 3,      // V_F^M
  kRingFlexion = 4,        // V_F^R
  kIndexMiddleSpread = 5,  // V_A^IM = norm(S_A^IM)
  kMiddleRingSpread = 6,   // V_A^MR = norm(S_A^MR)
};
constexpr std::size_t kFuzzyVariableCount = 7;
/// The config/YAML names of the variables: thumb_roll, thumb_flexion, index_flexion,
/// middle_flexion, ring_flexion, index_middle_abduction, middle_ring_abduction.
std::string_view fuzzy_variable_name(std::size_t variable);

/// The values of the seven inputs, each in [0, 1], indexed by FuzzyVariable.
using FuzzyInputs = std::array<double, kFuzzyVariableCount>;
/// Eq. 6: the memberships of the hand to each grasp type, TIe..disk, each in [0, 1].
using Alpha = std::array<double, kGraspTypeCount>;

/// Eq. 4's weights for one finger: V_F = Sat(a1 norm(S_D) + a2 norm(S_M) + a3 e^(-g(1 -
/// norm(S_P)))).
struct FlexionWeights {
  double a1 = 0.0;  // distal
  double a2 = 0.0;  // medium
  double a3 = 0.0;  // exponential term of the proximal joint
  bool operator==(const FlexionWeights&) const = default;
};

/// An edge of Eq. 7 between a and b (a < b), in the variable's units ([0, 1]).
struct Edge {
  double a = 0.0;
  double b = 1.0;
  bool operator==(const Edge&) const = default;
};

/// Eq. 7's falling edge: 1 for x <= a, 1 - 2((x-a)/(b-a))^2 up to the midpoint,
/// 2((b-x)/(b-a))^2 after it, 0 for x >= b. Requires a < b.
double falling_edge(double x, const Edge& e);
/// 1 - falling_edge(x, e).
double rising_edge(double x, const Edge& e);

/// The fuzzy sets of one variable. A = falling edge a_falls. B = min(rising b_rises, falling
/// b_falls), or the rising edge alone when b_falls is absent. C = rising edge c_rises; a
/// variable without c_rises has no set C (V_R^T: "A and B only").
struct VariableSets {
  Edge a_falls;
  Edge b_rises;
  std::optional<Edge> b_falls;
  std::optional<Edge> c_rises;
  bool operator==(const VariableSets&) const = default;
};

/// The degree of membership of one value to A, B and C (C is 0 without c_rises).
struct Memberships {
  double a = 0.0;
  double b = 0.0;
  double c = 0.0;
};
Memberships memberships(double x, const VariableSets& sets);

/// One antecedent of a rule: the set the variable must be in, or kAny ("-").
enum class Term : char { kAny = '-', kA = 'A', kB = 'B', kC = 'C' };

/// IF V_1 is X_1 AND ... AND V_7 is X_7 THEN G (Eq. 5), antecedents in FuzzyVariable order.
struct FuzzyRule {
  std::array<Term, kFuzzyVariableCount> when{};
  GraspType then = GraspType::kNone;
  bool operator==(const FuzzyRule&) const = default;
};

struct FuzzyConfig {
  /// Table I, per finger T, I, M, R (a3 = 0 for the thumb, which has no proximal sensor term).
  std::array<FlexionWeights, 4> weights{
      {{0.7, 0.3, 0.0}, {0.3, 0.6, 1.0}, {0.25, 0.75, 0.3}, {0.15, 0.6, 1.0}}};
  /// The gain g of Eq. 4's exponential term (the paper's 20), dimensionless.
  double proximal_gain = 20.0;
  /// Fig. 20 as docs/mapping.md reads it, per FuzzyVariable.
  std::array<VariableSets, kFuzzyVariableCount> sets = default_sets();
  /// Fig. 14's twelve rules.
  std::vector<FuzzyRule> rules = default_rules();
  /// GT = 1 + argmax(α) when max(α) >= τ, else 0 (pinned), in [0, 1].
  double tau = 0.5;

  static std::array<VariableSets, kFuzzyVariableCount> default_sets();
  static std::vector<FuzzyRule> default_rules();
  bool operator==(const FuzzyConfig&) const = default;
};

/// Eq. 2-4: the seven inputs from a normalised glove sample. The thumb's Eq. 4 proximal term
/// reads S_A^TI (the sensor Algorithm 3 uses for the thumb's proximal joint); with the paper's
/// a3 = 0 it does not matter.
FuzzyInputs fuzzy_inputs(const NormalisedGlove& g, const FuzzyConfig& c);
/// The FLC: min for AND and implication, max aggregation per grasp. Every α is in [0, 1]; a
/// grasp no rule names has α = 0. Rules must only name sets their variable has (the loader
/// checks it; a missing C counts as membership 0).
Alpha fuzzy_alpha(const FuzzyInputs& v, const FuzzyConfig& c);
/// The pinned GT rule: 1 + argmax(α) if max(α) >= tau, else kNone; ties go to the lower GT.
GraspType grasp_type(const Alpha& alpha, double tau);

/// The recogniser's whole output for one sample.
struct Recognition {
  FuzzyInputs inputs{};
  Alpha alpha{};
  GraspType gt = GraspType::kNone;
};
Recognition recognise(const NormalisedGlove& g, const FuzzyConfig& c);

}  // namespace teleop::mapping
