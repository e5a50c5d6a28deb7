#include "teleop/dataset/simulated.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include "teleop/core/error.hpp"
#include "teleop/core/format.hpp"

namespace teleop::dataset {

std::string simulated_operator_name(std::uint64_t seed) {
  return "synthetic-" + std::to_string(seed);
}

Dataset simulate_dataset(const synthetic::GestureOperatorConfig& op_config,
                         const SimulatedProtocol& p, std::int64_t start_ns) {
  if (p.classifier_repetitions < 1 || p.classifier_samples < 2 * p.classifier_repetitions ||
      p.progress_repetitions < 1 || p.direct_pairs < 1 || p.hold_samples < 1 ||
      p.rest_samples < 0 || !(p.rate_hz > 0.0) || !std::isfinite(p.rate_hz)) {
    throw Error(
        "simulated data set: every count must be at least 1 (classifier samples at least 2 per "
        "repetition, rest samples at least 0) and the rate above 0 Hz");
  }
  synthetic::GestureOperator op(op_config);
  Dataset d;
  d.info.operator_name = simulated_operator_name(op_config.seed);
  d.info.hand_length_cm = op_config.hand.length_cm;
  d.info.hand_width_cm = op_config.hand.width_cm;
  d.info.created = utc_text(start_ns);
  d.info.notes = "SIMULATED operator (teleop::synthetic::GestureOperator, seed " +
                 std::to_string(op_config.seed) + ")";
  const double period_ns = 1e9 / p.rate_hz;
  std::uint64_t seq = 0;
  const auto add = [&](const synthetic::GloveAngles& a, int performed) {
    GloveRow r;
    r.seq = seq;
    r.recv_ns =
        start_ns + static_cast<std::int64_t>(std::llround(static_cast<double>(seq) * period_ns));
    r.stamp_ns = r.recv_ns - 1'000'000;  // sampled 1 ms before the recorder had it
    r.performed = performed;
    r.angles = a;
    d.glove.push_back(r);
    ++seq;
  };
  const auto rest = [&]() {
    for (int i = 0; i < p.rest_samples; ++i) add(op.measure(synthetic::nominal_pose(1, 0.0)), 0);
  };
  const auto label = [&](Kind kind, int gesture, double level, int repetition,
                         std::uint64_t first) {
    Label l;
    l.kind = kind;
    l.gesture = gesture;
    l.level = level;
    l.repetition = repetition;
    l.first_seq = first;
    l.last_seq = seq - 1;
    d.labels.push_back(l);
    return &d.labels.back();
  };
  rest();
  for (int g = 1; g <= synthetic::kGestureCount; ++g) {
    for (int r = 0; r < p.classifier_repetitions; ++r) {
      op.start_repetition();
      // As synthetic::classification_data: the samples spread evenly over the repetitions.
      const int n = p.classifier_samples * (r + 1) / p.classifier_repetitions -
                    p.classifier_samples * r / p.classifier_repetitions;
      const std::uint64_t first = seq;
      for (int k = 0; k < n; ++k) add(op.sample(g, static_cast<double>(k) / (n - 1)), g);
      label(Kind::kClassifier, g, 0.0, r + 1, first);
      rest();
    }
  }
  for (int g = 1; g <= synthetic::kGestureCount; ++g) {
    for (const double level : kLevels) {
      for (int r = 0; r < p.progress_repetitions; ++r) {
        op.start_repetition();
        const synthetic::GloveAngles a = op.actual(g, level);
        const std::uint64_t first = seq;
        for (int k = 0; k < p.hold_samples; ++k) add(op.measure(a), g);
        label(Kind::kProgress, g, level, r + 1, first);
        rest();
      }
    }
  }
  std::mt19937_64 mixer(0x5eedULL ^ op_config.seed);
  for (int i = 0; i < p.direct_pairs; ++i) {
    const synthetic::GloveAngles a = op.random_pose();
    const std::uint64_t first = seq;
    for (int k = 0; k < p.hold_samples; ++k) add(op.measure(a), 0);
    Label* l = label(Kind::kDirect, 0, 0.0, i + 1, first);
    const synthetic::MotorCommands m = synthetic::mirrored_motors(a);
    for (std::size_t j = 0; j < kMotors; ++j) {
      const double u = static_cast<double>(mixer() >> 11) * 0x1.0p-53;
      l->motors[j] = std::clamp(m[j] + p.mixer_noise * (2.0 * u - 1.0), 0.0, 1.0);
    }
    rest();
  }
  return d;
}

}  // namespace teleop::dataset
