#pragma once
// A scripted, seeded operator wearing a 22-channel CyberGlove: free motion of every finger
// (flexion waves with per-finger phase, spreading and closing the fingers, thumb roll).
// Deterministic for a given seed and sequence of times.

#include <cstdint>
#include <random>
#include <vector>

namespace teleop::synthetic {

struct SyntheticGloveConfig {
  std::uint64_t seed = 42;
  double period_s = 4.0;        // one open-close cycle, s
  double noise_counts = 1.0;    // standard deviation of sensor noise, raw counts
  double low_counts = 30.0;     // sensor value of a fully extended joint, raw counts
  double high_counts = 220.0;   // sensor value of a fully flexed joint, raw counts
};

class SyntheticGlove {
 public:
  explicit SyntheticGlove(const SyntheticGloveConfig& config);
  /// The 22 raw counts (0..255) the glove reads at `t_s` seconds into the session.
  std::vector<double> sample(double t_s);

 private:
  SyntheticGloveConfig config_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> noise_;
};

}  // namespace teleop::synthetic
