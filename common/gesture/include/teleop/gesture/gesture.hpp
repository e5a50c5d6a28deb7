#pragma once
// Paper 2, Section II-A: an SVM classifies the glove's 20 joint angles into one of three
// gestures, that gesture's linear regression estimates its progress p (clamped to [0, 1]),
// and the robot command is the linear interpolation of the gesture's six waypoints recorded
// at p = 0, 0.2, ..., 1. Another robot hand is another set of waypoints; the models stay.
//
// Inputs: 20 glove joint angles in rad (GLOVE_JOINT_ANGLES20, layout in
// teleop/synthetic/synthetic_gesture.hpp). Outputs: 12 ADAPT motor commands, each in [0, 1].

#include <array>
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "teleop/learning/linear_regression.hpp"
#include "teleop/learning/svm.hpp"

namespace teleop::gesture {

constexpr std::size_t kGloveAngles = 20;
constexpr std::size_t kMotors = 12;
constexpr std::size_t kGestures = 3;   // ids 1..3
constexpr std::size_t kWaypoints = 6;  // at p = 0, 0.2, ..., 1

using Motors = std::array<double, kMotors>;

enum class Gesture : int { kPower = 1, kSemiPower = 2, kPrecision = 3 };
/// "power", "semi-power", "precision".
std::string_view gesture_name(Gesture g);
std::optional<Gesture> gesture_from_name(std::string_view name);
inline Gesture gesture_at(std::size_t i) { return static_cast<Gesture>(static_cast<int>(i) + 1); }
inline std::size_t index_of(Gesture g) { return static_cast<std::size_t>(static_cast<int>(g) - 1); }

/// Per gesture, the motor commands at p = 0, 0.2, ..., 1.
using Waypoints = std::array<std::array<Motors, kWaypoints>, kGestures>;
/// The built-in ADAPT waypoints (config/mapping/adapt_manus.yaml holds the same values).
const Waypoints& default_adapt_waypoints();

/// Linear interpolation of `g`'s waypoints at p (clamped to [0, 1]); exact at the waypoints.
Motors playback(const Waypoints& w, Gesture g, double p);

/// The classifier and the three progress regressions: one model file, kind "gesture".
struct GestureModel {
  learning::SvmModel classifier;                          // labels 1..3
  std::array<learning::LinearModel, kGestures> progress;  // by gesture id - 1
};
std::string gesture_model_text(const GestureModel& m);
/// @throws learning::ModelError naming `file` when the text is not a valid gesture model of
/// 20 inputs and labels 1..3.
GestureModel parse_gesture_model(std::string text, const std::string& file);
GestureModel load_gesture_model(const std::string& path);

struct LearnedResult {
  int gesture = 0;        // 1..3; 0 for the direct mapping
  double progress = 0.0;  // p in [0, 1]; 0 for the direct mapping
  Motors motors{};        // each in [0, 1]
};

class GestureMapping {
 public:
  GestureMapping(GestureModel model, const Waypoints& waypoints);
  /// nullopt when `angles` has not 20 values or one is not finite, or the progress regression
  /// is not finite for them.
  [[nodiscard]] std::optional<LearnedResult> map(std::span<const double> angles) const;
  Gesture classify(std::span<const double> angles) const;
  double progress(Gesture g, std::span<const double> angles) const;

 private:
  GestureModel model_;
  Waypoints waypoints_;
};

}  // namespace teleop::gesture
