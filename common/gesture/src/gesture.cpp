#include "teleop/gesture/gesture.hpp"

#include <algorithm>
#include <cmath>

namespace teleop::gesture {
namespace {

constexpr std::string_view kKind = "gesture";

bool finite_angles(std::span<const double> angles) {
  if (angles.size() != kGloveAngles) return false;
  return std::all_of(angles.begin(), angles.end(), [](double v) { return std::isfinite(v); });
}

}  // namespace

std::string_view gesture_name(Gesture g) {
  switch (g) {
    case Gesture::kPower:
      return "power";
    case Gesture::kSemiPower:
      return "semi-power";
    case Gesture::kPrecision:
      return "precision";
  }
  return "?";
}

std::optional<Gesture> gesture_from_name(std::string_view name) {
  for (std::size_t i = 0; i < kGestures; ++i) {
    if (gesture_name(gesture_at(i)) == name) return gesture_at(i);
  }
  return std::nullopt;
}

const Waypoints& default_adapt_waypoints() {
  static const Waypoints w = {{
#include "default_waypoints.inc"
  }};
  return w;
}

Motors playback(const Waypoints& w, Gesture g, double p) {
  const auto& points = w[index_of(g)];
  const double s = std::clamp(p, 0.0, 1.0) * static_cast<double>(kWaypoints - 1);
  const auto i = std::min(static_cast<std::size_t>(s), kWaypoints - 2);
  const double t = s - static_cast<double>(i);
  Motors out{};
  for (std::size_t m = 0; m < kMotors; ++m) {
    // t == 0 and t == 1 give the waypoints exactly.
    out[m] = t == 1.0 ? points[i + 1][m] : points[i][m] + t * (points[i + 1][m] - points[i][m]);
  }
  return out;
}

std::string gesture_model_text(const GestureModel& m) {
  learning::ModelWriter w(kKind);
  m.classifier.write(w);
  for (const auto& r : m.progress) learning::write_linear(w, "progress", r);
  return w.finish();
}

GestureModel parse_gesture_model(std::string text, const std::string& file) {
  learning::ModelReader r(std::move(text), kKind, file);
  GestureModel m;
  m.classifier = learning::SvmModel::read(r);
  if (m.classifier.features() != kGloveAngles) {
    r.fail("the classifier reads " + std::to_string(m.classifier.features()) +
           " inputs, this mapping gives it " + std::to_string(kGloveAngles) + " glove angles");
  }
  std::vector<int> labels = m.classifier.labels();
  std::sort(labels.begin(), labels.end());
  if (labels != std::vector<int>{1, 2, 3}) {
    r.fail("the classifier's labels must be the gesture ids 1, 2, 3");
  }
  for (auto& p : m.progress) p = learning::read_linear(r, "progress", kGloveAngles);
  r.finish();
  return m;
}

GestureModel load_gesture_model(const std::string& path) {
  return parse_gesture_model(learning::read_model_text(path), path);
}

GestureMapping::GestureMapping(GestureModel model, const Waypoints& waypoints)
    : model_(std::move(model)), waypoints_(waypoints) {}

Gesture GestureMapping::classify(std::span<const double> angles) const {
  return static_cast<Gesture>(model_.classifier.predict(angles));
}

double GestureMapping::progress(Gesture g, std::span<const double> angles) const {
  return std::clamp(model_.progress[index_of(g)].predict(angles), 0.0, 1.0);
}

std::optional<LearnedResult> GestureMapping::map(std::span<const double> angles) const {
  if (!finite_angles(angles)) return std::nullopt;
  LearnedResult r;
  const Gesture g = classify(angles);
  r.gesture = static_cast<int>(g);
  // As in DirectMapping::map: a regression that overflows is refused, never played back.
  if (!std::isfinite(model_.progress[index_of(g)].predict(angles))) return std::nullopt;
  r.progress = progress(g, angles);
  r.motors = playback(waypoints_, g, r.progress);
  return r;
}

}  // namespace teleop::gesture
